//! Unit tests of the grip kinematics: TV1 of the shared vectors, validation, and agreement
//! with an independent world-frame solver on random grips.

use super::testutil::WorldSolver;
use super::*;
use crate::geometry::{rot, Point, Vector};
use crate::polygon::Polygon;
use std::f64::consts::PI;

fn tv1() -> (Polygon, Grip) {
    let tri = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
    let g = Grip::new(
        &tri,
        [(0, Point::new(2.5, 0.0)), (2, Point::new(0.9, 2.25))],
        1,
    )
    .unwrap();
    (tri, g)
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

fn pclose(a: &Point, b: [f64; 2], tol: f64) -> bool {
    (a.x - b[0]).abs() <= tol && (a.y - b[1]).abs() <= tol
}

#[test]
fn tv1_prop21_centre_circle_tracker() {
    let (_, g) = tv1();
    assert!(pclose(&g.centre(), [2.5, 1.61], 1e-12));
    let (c, r) = g.circle();
    assert!(pclose(&c, [1.25, 0.8050000000000002], 1e-12));
    assert!(close(r, 1.486783440854787, 1e-12));
    // r = |PQ| / (2 sin A)
    let pq = (g.fixed()[0].point - g.fixed()[1].point).norm();
    assert!(close(pq, 2.760887538455705, 1e-12));
    assert!(close(r, pq / (2.0 * g.apex_angle().sin()), 1e-12));
    assert!(close(g.apex_angle(), 1.1902899496825317, 1e-12));
    let m = g.contacts(0.0)[2];
    assert!(pclose(&m, [3.848780487804878, 2.689024390243903], 1e-12));
    assert!(close(
        (m - Point::new(6.0, 0.0)).norm(),
        3.443631449643764,
        1e-12
    ));
    // Q = (0.9, 2.25) is 1e-16 off AC in binary: projected, not rejected
    assert!((g.fixed()[1].point - Point::new(0.9, 2.25)).norm() < 1e-15);
}

#[test]
fn tv1_pusher_icr_prop24_prop25_sense() {
    let (_, g) = tv1();
    let (d, h) = g.pusher_circle();
    assert!(pclose(
        &d,
        [0.19024390243902456, -0.23780487804878092],
        1e-12
    ));
    assert!(close(h, 4.685212856658182, 1e-12));
    let p = g.pose(0.3);
    assert!(pclose(
        &Point::from(p.t),
        [0.6728676724459055, -0.5651982617460852],
        1e-12
    ));
    assert!((g.prop24_translation(0.3) - p.t).norm() < 1e-12);
    let u = g.prop24_u(0.3);
    assert!(pclose(
        &Point::from(u),
        [-0.47578753272475666, 0.7388005166533489],
        1e-12
    ));
    // u is the translation block of S = T^-1: u = -rot(-phi) t
    assert!((u + rot(-0.3, &p.t)).norm() < 1e-12);
    // the printed (wrong) formula swaps q1 and q2
    let (q1, q2) = (g.fixed()[0].point.coords, g.fixed()[1].point.coords);
    let dd = crate::geometry::det(&q1, &q2);
    let r = |q: &Vector| rot(-0.3, q);
    let printed = q2 * (-crate::geometry::det(&r(&q2), &q2) / dd)
        + q1 * (crate::geometry::det(&r(&q1), &q1) / dd);
    assert!(pclose(
        &Point::from(printed),
        [0.5432186767691708, -0.6941769654474865],
        1e-12
    ));
    assert!((printed - u).norm() > 1.0);
    assert!(pclose(&Point::from(g.prop25_c()), [2.5, 1.61], 1e-12));
    assert!(pclose(&g.icr(0.0), [2.5, 1.61], 1e-12));
    let x = Point::new(5.375304952445576, 0.7808688094430304);
    assert_eq!(g.sense(&x, None).unwrap(), -1);
    assert_eq!(g.sense(&x, Some(1)).unwrap(), -1);
    // the foot M of G on BC: a push there passes through G
    let m = g.contacts(0.0)[2];
    assert!(g.sense(&m, Some(1)).unwrap().abs() <= 1);
    assert_eq!(g.sense(&Point::new(2.0, 5.0), Some(1)).unwrap(), 1); // C side: ccw
    assert_eq!(g.sense(&Point::new(6.0, 0.0), Some(1)).unwrap(), -1); // B side: cw
}

#[test]
fn tv1_limits_and_blocks() {
    let (_, g) = tv1();
    let l = g.limits();
    assert!(close(l.ccw.angle, 0.9986506030475524, 1e-12));
    assert!(close(l.cw.angle, 0.9526521008597091, 1e-12));
    let r = l.cw.reason.unwrap();
    assert_eq!(
        (r.role, r.edge, r.end, r.vertex),
        (Role::Fixed1, 2, EdgeEnd::End, 0)
    );
    let cw = g.block_angle(Direction::Cw).unwrap();
    assert!(close(cw.angle, 0.5721457237473444, 1e-12));
    assert_eq!((cw.role, cw.edge), (Role::Fixed0, 0));
    let ccw = g.block_angle(Direction::Ccw).unwrap();
    assert!(close(ccw.angle, 0.6181442259351871, 1e-12));
    // poses and object-frame contacts at the blocks
    let p = g.pose(-cw.angle);
    assert!(pclose(&Point::from(p.t), [0.0, 1.61], 1e-12));
    let x = g.contacts_object(-cw.angle);
    assert!(pclose(&x[0], [2.9735668817095746, 0.0], 1e-12));
    assert!(pclose(
        &x[1],
        [0.4101471560978725, 1.025367890244681],
        1e-12
    ));
    assert!(pclose(&x[2], [4.818952929447638, 1.476308838190452], 1e-12));
    let p = g.pose(ccw.angle);
    assert!(pclose(&Point::from(p.t), [1.6, -0.64], 1e-12));
    let x = g.contacts_object(ccw.angle);
    assert!(pclose(&x[1], [1.104355015382282, 2.760887538455705], 1e-12));
    // at the block the world grip centre is on the leading contact
    assert!((g.icr(-cw.angle) - g.fixed()[0].point).norm() < 1e-12);
    assert!((g.icr(ccw.angle) - g.fixed()[1].point).norm() < 1e-12);
}

#[test]
fn tv3_robust_step_turns_by_the_apex_angle() {
    let tri = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
    let x0 = Point::new(2.491020284850828, 0.0);
    // foot of X0 on CA (edge 2) and on BC (edge 1)
    let foot = |e: usize| {
        let (a, b) = tri.edge(e);
        let d = b - a;
        a + d * ((x0 - a).dot(&d) / d.norm_squared())
    };
    let g = Grip::new(&tri, [(0, x0), (2, foot(2))], 1).unwrap();
    assert!((g.centre() - x0).norm() < 1e-12);
    let b = g.block_angle(Direction::Ccw).unwrap();
    assert!(close(b.angle, 1.190289949682532, 1e-12));
    assert_eq!(b.role, Role::Fixed1);
    let gl = g.g_object(b.angle);
    assert!(pclose(&gl, [0.9251417084025411, 2.312854271006352], 1e-12));
    // G sits on the first contact: it is excluded, the cw event is about Fixed1 or none
    if let Some(c) = g.block_candidate(Direction::Cw) {
        assert_eq!(c.role, Role::Fixed1);
    }
}

#[test]
fn validation_errors_name_the_bad_value() {
    let tri = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
    let p = Point::new(2.5, 0.0);
    let q = Point::new(0.9, 2.25);
    let msg = |r: Result<Grip>| match r {
        Err(Error::InvalidGrip(m)) => m,
        other => panic!("expected InvalidGrip, got {other:?}"),
    };
    assert!(msg(Grip::new(&tri, [(0, p), (2, q)], 0)).contains("tracker edge 0"));
    assert!(msg(Grip::new(&tri, [(0, p), (0, p)], 1)).contains("same edge 0"));
    assert!(msg(Grip::new(&tri, [(0, p), (5, q)], 1)).contains("index 5"));
    assert!(msg(Grip::new(&tri, [(0, Point::new(2.5, 0.01)), (2, q)], 1)).contains("off edge 0"));
    assert!(msg(Grip::new(&tri, [(0, Point::new(7.0, 0.0)), (2, q)], 1)).contains("(7, 0)"));
    // rho = 0: both contacts at the apex A
    let a = Point::new(0.0, 0.0);
    assert!(msg(Grip::new(&tri, [(0, a), (2, a)], 1)).contains("rho = 0"));
    // parallel fixed edges: a rectangle's opposite sides
    let sq = Polygon::new(&[[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]).unwrap();
    let m = msg(Grip::new(
        &sq,
        [(0, Point::new(1.0, 0.0)), (2, Point::new(1.0, 1.0))],
        1,
    ));
    assert!(m.contains("parallel"), "{m}");
    // normals not positively spanning: three edges of a square
    let m = msg(Grip::new(
        &sq,
        [(0, Point::new(1.0, 0.0)), (1, Point::new(2.0, 0.5))],
        2,
    ));
    assert!(m.contains("positively span"), "{m}");
    // tracker foot off its edge: obtuse triangle, G beyond the short edge
    let obt = Polygon::new(&[[0.0, 0.0], [10.0, 0.0], [1.0, 1.0]]).unwrap();
    let r = Grip::new(
        &obt,
        [(0, Point::new(9.0, 0.0)), (1, Point::new(5.5, 0.5))],
        2,
    );
    if let Err(Error::InvalidGrip(m)) = &r {
        assert!(m.contains("foot") || m.contains("span"), "{m}");
    }
}

/// A tiny deterministic RNG (xorshift64*).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545F4914F6CDD1D) >> 11) as f64) / ((1u64 << 53) as f64)
    }
}

/// Random valid grips on random triangles and convex polygons.
type GripSpec = (Polygon, [(usize, Point); 2], usize);

fn random_grips(seed: u64, count: usize) -> Vec<GripSpec> {
    let mut rng = Rng(seed);
    let mut out = Vec::new();
    while out.len() < count {
        let n = 3 + (rng.next() * 4.0) as usize;
        let mut angs: Vec<f64> = (0..n).map(|_| rng.next() * 2.0 * PI).collect();
        angs.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let pts: Vec<[f64; 2]> = angs
            .iter()
            .map(|a| [3.0 * a.cos() + 0.5, 2.0 * a.sin() - 0.25])
            .collect();
        let Ok(poly) = Polygon::new(&pts) else {
            continue;
        };
        let i = (rng.next() * n as f64) as usize % n;
        let j = (rng.next() * n as f64) as usize % n;
        let k = (rng.next() * n as f64) as usize % n;
        let at = |e: usize, s: f64| {
            let (a, b) = poly.edge(e);
            a + (b - a) * s
        };
        let fi = at(i, rng.next());
        let fj = at(j, rng.next());
        if Grip::new(&poly, [(i, fi), (j, fj)], k).is_ok() {
            out.push((poly.clone(), [(i, fi), (j, fj)], k));
        }
    }
    out
}

#[test]
fn pose_agrees_with_world_solver_on_random_grips() {
    let mut obtuse = 0;
    for (poly, fixed, k) in random_grips(7, 300) {
        let g = Grip::new(&poly, fixed, k).unwrap();
        if g.apex_angle() > PI / 2.0 {
            obtuse += 1;
        }
        let ws = WorldSolver {
            poly: &poly,
            fixed,
            tracker: k,
        };
        let scale = poly.diameter();
        for &phi in &[-1.3, -0.4, -0.01, 0.0, 0.02, 0.5, 1.1, 2.5] {
            let st = ws.solve(phi);
            let p = g.pose(phi);
            let tol = 1e-9 * scale.max(g.rho()).max(g.apex().coords.norm());
            assert!((p.t - st.t).norm() < tol, "t {:?} vs {:?}", p.t, st.t);
            let x = g.contacts_object(phi);
            for (xr, sr) in x.iter().zip(st.obj.iter()) {
                assert!((xr - sr).norm() < tol);
            }
            assert!((g.icr(phi) - st.g_world).norm() < tol);
            assert!((g.prop24_translation(phi) - p.t).norm() < tol);
            // Cor 2.7: the tracker turns about D by phi
            let (d, h) = g.pusher_circle();
            let m = g.contacts(phi)[2];
            assert!(((m - d).norm() - h).abs() < tol);
            let m0 = g.contacts(0.0)[2];
            assert!(((m - d) - rot(phi, &(m0 - d))).norm() < tol);
        }
    }
    assert!(obtuse > 10, "want obtuse apexes too, got {obtuse}");
}

#[test]
fn limits_and_blocks_agree_with_world_root_find() {
    for (poly, fixed, k) in random_grips(11, 60) {
        let g = Grip::new(&poly, fixed, k).unwrap();
        let ws = WorldSolver {
            poly: &poly,
            fixed,
            tracker: k,
        };
        for dir in [Direction::Ccw, Direction::Cw] {
            let lim = g.limit(dir);
            let num = ws.limit(dir.sign(), 2.0 * PI);
            assert!(
                (lim.angle - num).abs() < 1e-6,
                "{dir}: {} vs {num}",
                lim.angle
            );
            if let Some(r) = lim.reason {
                let s = g.foot_parameter(r.role, dir.sign() * lim.angle);
                let want = if r.end == EdgeEnd::Start { 0.0 } else { 1.0 };
                assert!((s - want).abs() < 1e-9);
            }
            let cand = g.block_candidate(dir);
            let reach: Vec<f64> = (0..2)
                .filter_map(|r| {
                    // skip a contact G sits on at pose 0
                    if (g.centre() - g.fixed()[r].point).norm() < 1e-12 {
                        None
                    } else {
                        ws.reach(dir.sign(), r, 2.0 * PI)
                    }
                })
                .collect();
            let first = reach.iter().cloned().fold(f64::INFINITY, f64::min);
            match cand {
                Some(c) => assert!((c.angle - first).abs() < 1e-6, "{} vs {first}", c.angle),
                None => assert!(first.is_infinite()),
            }
            match g.block_angle(dir) {
                Some(b) => assert!(b.angle <= num + 1e-9),
                None => assert!(first > num - 1e-9),
            }
        }
    }
}

#[test]
fn exact_sitting_start_with_zero_tolerance() {
    // A(0,0), B(8,0), C(4,8) is acute; X0 = (5,0), its foot (1,2) on CA is exact in binary,
    // so G = X0 exactly: the start of a robust step, decided with no tolerance at all
    let tri = Polygon::new(&[[0.0, 0.0], [8.0, 0.0], [4.0, 8.0]]).unwrap();
    let strict = GripOptions {
        on_edge_tol: 0.0,
        ..GripOptions::default()
    };
    let g = Grip::with_options(
        std::sync::Arc::new(tri.clone()),
        [(0, Point::new(5.0, 0.0)), (2, Point::new(1.0, 2.0))],
        1,
        strict,
    )
    .unwrap();
    assert_eq!(g.centre(), Point::new(5.0, 0.0));
    assert!(g.sits_on(Role::Fixed0) && !g.sits_on(Role::Fixed1));
    let b = g.block_angle(Direction::Ccw).unwrap();
    let angle_a = (2.0f64).atan2(1.0);
    assert!(close(b.angle, angle_a, 1e-12) && b.role == Role::Fixed1);
    // G lands on CA at distance 5 from A
    let gl = g.g_object(b.angle);
    assert!(close(gl.coords.norm(), 5.0, 1e-12) && close(gl.y, 2.0 * gl.x, 1e-12));
    // clockwise, G leaves AB inward and reaches no fixed contact before Q reaches A
    assert!(g.block_angle(Direction::Cw).is_none());
}

#[test]
fn contact_at_a_vertex_leaves_at_once_or_moves_inward() {
    // fixed contact exactly at vertex A on AB, moving outward under ccw rotation
    let tri = Polygon::new(&[[0.0, 0.0], [8.0, 0.0], [4.0, 8.0]]).unwrap();
    let g = Grip::new(
        &tri,
        [(0, Point::new(0.0, 0.0)), (1, Point::new(6.0, 4.0))],
        2,
    )
    .unwrap();
    let ws = WorldSolver {
        poly: &tri,
        fixed: [(0, Point::new(0.0, 0.0)), (1, Point::new(6.0, 4.0))],
        tracker: 2,
    };
    for dir in [Direction::Ccw, Direction::Cw] {
        let lim = g.limit(dir);
        let num = ws.limit(dir.sign(), 2.0 * PI);
        assert!(
            (lim.angle - num).abs() < 1e-6,
            "{dir}: {} vs {num}",
            lim.angle
        );
    }
    let zero = [g.limit(Direction::Ccw), g.limit(Direction::Cw)]
        .into_iter()
        .filter(|l| l.angle == 0.0)
        .collect::<Vec<_>>();
    assert_eq!(
        zero.len(),
        1,
        "exactly one direction leaves the vertex at once"
    );
    let r = zero[0].reason.unwrap();
    assert_eq!(
        (r.role, r.edge, r.end, r.vertex),
        (Role::Fixed0, 0, EdgeEnd::Start, 0)
    );
}

#[test]
fn tracker_foot_exactly_at_a_vertex() {
    // A(0,0), B(40,0), C(20,40); G = (30,-5) lies on the inward normal line of BC at B, so
    // the tracker's foot is exactly B (the start of edge 1): valid (closed edge), and one
    // direction of rotation moves it off at once
    let tri = Polygon::new(&[[0.0, 0.0], [40.0, 0.0], [20.0, 40.0]]).unwrap();
    let fixed = [(0, Point::new(30.0, 0.0)), (2, Point::new(4.0, 8.0))];
    let strict = GripOptions {
        on_edge_tol: 0.0,
        ..GripOptions::default()
    };
    let g = Grip::with_options(std::sync::Arc::new(tri.clone()), fixed, 1, strict).unwrap();
    assert_eq!(g.centre(), Point::new(30.0, -5.0));
    assert_eq!(g.side_at_zero(Role::Tracker, false), 0);
    let ws = WorldSolver {
        poly: &tri,
        fixed,
        tracker: 1,
    };
    let mut at_once = 0;
    for dir in [Direction::Ccw, Direction::Cw] {
        let lim = g.limit(dir);
        let num = ws.limit(dir.sign(), 2.0 * PI);
        assert!(
            (lim.angle - num).abs() < 1e-6,
            "{dir}: {} vs {num}",
            lim.angle
        );
        if lim.angle == 0.0 {
            at_once += 1;
            let r = lim.reason.unwrap();
            assert_eq!(
                (r.role, r.edge, r.end, r.vertex),
                (Role::Tracker, 1, EdgeEnd::Start, 1)
            );
        }
    }
    assert_eq!(at_once, 1);
    // with the first contact moved by 0.5, the tracker's foot falls before B: an error
    let off = [(0, Point::new(30.5, 0.0)), (2, Point::new(4.0, 8.0))];
    match Grip::new(&tri, off, 1) {
        Err(Error::InvalidGrip(m)) => assert!(m.contains("foot"), "{m}"),
        other => panic!("expected the tracker's foot off its edge, got {other:?}"),
    }
}

#[test]
fn with_centre_agrees_with_the_contact_form() {
    let (tri, g) = tv1();
    let h = Grip::with_centre(
        std::sync::Arc::new(tri),
        g.centre(),
        [0, 2],
        1,
        GripOptions::default(),
    )
    .unwrap();
    for phi in [-0.9, -0.2, 0.0, 0.4, 0.95] {
        assert!((g.pose(phi).t - h.pose(phi).t).norm() < 1e-12);
        for (a, b) in g.contacts(phi).iter().zip(h.contacts(phi).iter()) {
            assert!((a - b).norm() < 1e-12);
        }
    }
    assert_eq!(
        g.block_angle(Direction::Cw).map(|b| b.role),
        h.block_angle(Direction::Cw).map(|b| b.role)
    );
    for (poly, fixed, k) in random_grips(5, 100) {
        let g = Grip::new(&poly, fixed, k).unwrap();
        let h = Grip::with_centre(
            std::sync::Arc::new(poly.clone()),
            g.centre(),
            [fixed[0].0, fixed[1].0],
            k,
            GripOptions {
                on_edge_tol: 1e-9,
                ..GripOptions::default()
            },
        )
        .unwrap();
        let scale = poly.diameter().max(g.rho());
        for phi in [-0.7, 0.3, 1.2] {
            assert!((g.pose(phi).t - h.pose(phi).t).norm() < 1e-9 * scale);
        }
    }
    // a centre whose foot is off a fixed edge is an error naming it
    let tri = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
    let e = Grip::with_centre(
        std::sync::Arc::new(tri),
        Point::new(7.0, 1.0),
        [0, 2],
        1,
        GripOptions::default(),
    );
    assert!(matches!(e, Err(Error::InvalidGrip(m)) if m.contains("off edge 0")));
}

#[test]
fn far_apex_of_nearly_parallel_edges_stays_accurate() {
    // the unit square through cos/sin of multiples of pi/2: opposite edges are only nearly
    // parallel in binary, their apex is ~1e16 away. A robust step on (E2, E0) turns by
    // 2.2e-16 and carries the grip centre from (-0.5,-0.5) on E2 to (0.5, 0.5) on E0
    let h = std::f64::consts::FRAC_PI_2;
    let pts: Vec<[f64; 2]> = (0..4)
        .map(|k| [(k as f64 * h).cos(), (k as f64 * h).sin()])
        .collect();
    let sq = std::sync::Arc::new(Polygon::new(&pts).unwrap());
    let g = Grip::with_centre(
        sq.clone(),
        Point::new(-0.5000000000000002, -0.5),
        [2, 0],
        3,
        GripOptions::default(),
    )
    .unwrap();
    assert!(g.apex().coords.norm() > 1e15);
    let b = g.block_angle(Direction::Ccw).unwrap();
    assert!(b.angle > 0.0 && b.angle < 1e-15 && b.role == Role::Fixed1);
    let land = g.g_object(b.angle);
    assert!((land - Point::new(0.5, 0.5)).norm() < 1e-9, "{land:?}");
    // the fixed contacts stay on their edge lines and the motion is a near translation
    let x = g.contacts_object(b.angle);
    assert!((x[1] - land).norm() < 1e-9);
    let p = g.pose(b.angle);
    assert!((p.apply(&x[0]) - g.fixed()[0].point).norm() < 1e-9);
    assert!((p.apply(&x[1]) - g.fixed()[1].point).norm() < 1e-9);
}
