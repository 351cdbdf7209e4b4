//! The Butcher tableau of DOP853 and its order conditions.
//!
//! An explicit Runge–Kutta method with stages `k_s = f(t + c_s h, y + h
//! sum_j a_sj k_j)` and weights `b` has order `p` when `sum_s b_s Phi_s(t)
//! = 1 / gamma(t)` for every rooted tree `t` with at most `p` nodes
//! (Butcher's conditions; Hairer–Nørsett–Wanner, Section II.2). The unit
//! tests of this module check them for the 8th-order weights, the
//! embedded 5th- and 3rd-order estimators and the 7th-order continuous
//! extension.

/// The DOP853 tableau, as published by Hairer–Nørsett–Wanner (`dop853.f`).
///
/// Stages are numbered from 0 here: stage `s` of the paper is index
/// `s - 1`. Stages 0..=11 form the 8th-order method, stage 12 is the
/// evaluation at the new point (its row is `B`, `c = 1`), stages 13..=15
/// are the extra stages of the dense output.
#[allow(clippy::excessive_precision)]
pub(crate) mod coef {
    pub const C2: f64 = 0.526001519587677318785587544488e-01;
    pub const C3: f64 = 0.789002279381515978178381316732e-01;
    pub const C4: f64 = 0.118350341907227396726757197510e+00;
    pub const C5: f64 = 0.281649658092772603273242802490e+00;
    pub const C6: f64 = 0.333333333333333333333333333333e+00;
    pub const C7: f64 = 0.25e+00;
    pub const C8: f64 = 0.307692307692307692307692307692e+00;
    pub const C9: f64 = 0.651282051282051282051282051282e+00;
    pub const C10: f64 = 0.6e+00;
    pub const C11: f64 = 0.857142857142857142857142857142e+00;
    pub const C14: f64 = 0.1e+00;
    pub const C15: f64 = 0.2e+00;
    pub const C16: f64 = 0.777777777777777777777777777778e+00;

    pub const B1: f64 = 5.42937341165687622380535766363e-2;
    pub const B6: f64 = 4.45031289275240888144113950566e0;
    pub const B7: f64 = 1.89151789931450038304281599044e0;
    pub const B8: f64 = -5.8012039600105847814672114227e0;
    pub const B9: f64 = 3.1116436695781989440891606237e-1;
    pub const B10: f64 = -1.52160949662516078556178806805e-1;
    pub const B11: f64 = 2.01365400804030348374776537501e-1;
    pub const B12: f64 = 4.47106157277725905176885569043e-2;

    pub const BHH1: f64 = 0.244094488188976377952755905512e+00;
    pub const BHH2: f64 = 0.733846688281611857341361741547e+00;
    pub const BHH3: f64 = 0.220588235294117647058823529412e-01;

    pub const ER1: f64 = 0.1312004499419488073250102996e-01;
    pub const ER6: f64 = -0.1225156446376204440720569753e+01;
    pub const ER7: f64 = -0.4957589496572501915214079952e+00;
    pub const ER8: f64 = 0.1664377182454986536961530415e+01;
    pub const ER9: f64 = -0.3503288487499736816886487290e+00;
    pub const ER10: f64 = 0.3341791187130174790297318841e+00;
    pub const ER11: f64 = 0.8192320648511571246570742613e-01;
    pub const ER12: f64 = -0.2235530786388629525884427845e-01;

    pub const A21: f64 = 5.26001519587677318785587544488e-2;
    pub const A31: f64 = 1.97250569845378994544595329183e-2;
    pub const A32: f64 = 5.91751709536136983633785987549e-2;
    pub const A41: f64 = 2.95875854768068491816892993775e-2;
    pub const A43: f64 = 8.87627564304205475450678981324e-2;
    pub const A51: f64 = 2.41365134159266685502369798665e-1;
    pub const A53: f64 = -8.84549479328286085344864962717e-1;
    pub const A54: f64 = 9.24834003261792003115737966543e-1;
    pub const A61: f64 = 3.7037037037037037037037037037e-2;
    pub const A64: f64 = 1.70828608729473871279604482173e-1;
    pub const A65: f64 = 1.25467687566822425016691814123e-1;
    pub const A71: f64 = 3.7109375e-2;
    pub const A74: f64 = 1.70252211019544039314978060272e-1;
    pub const A75: f64 = 6.02165389804559606850219397283e-2;
    pub const A76: f64 = -1.7578125e-2;

    pub const A81: f64 = 3.70920001185047927108779319836e-2;
    pub const A84: f64 = 1.70383925712239993810214054705e-1;
    pub const A85: f64 = 1.07262030446373284651809199168e-1;
    pub const A86: f64 = -1.53194377486244017527936158236e-2;
    pub const A87: f64 = 8.27378916381402288758473766002e-3;

    pub const A91: f64 = 6.24110958716075717114429577812e-1;
    pub const A94: f64 = -3.36089262944694129406857109825e0;
    pub const A95: f64 = -8.68219346841726006818189891453e-1;
    pub const A96: f64 = 2.75920996994467083049415600797e1;
    pub const A97: f64 = 2.01540675504778934086186788979e1;
    pub const A98: f64 = -4.34898841810699588477366255144e1;

    pub const A101: f64 = 4.77662536438264365890433908527e-1;
    pub const A104: f64 = -2.48811461997166764192642586468e0;
    pub const A105: f64 = -5.90290826836842996371446475743e-1;
    pub const A106: f64 = 2.12300514481811942347288949897e1;
    pub const A107: f64 = 1.52792336328824235832596922938e1;
    pub const A108: f64 = -3.32882109689848629194453265587e1;
    pub const A109: f64 = -2.03312017085086261358222928593e-2;

    pub const A111: f64 = -9.3714243008598732571704021658e-1;
    pub const A114: f64 = 5.18637242884406370830023853209e0;
    pub const A115: f64 = 1.09143734899672957818500254654e0;
    pub const A116: f64 = -8.14978701074692612513997267357e0;
    pub const A117: f64 = -1.85200656599969598641566180701e1;
    pub const A118: f64 = 2.27394870993505042818970056734e1;
    pub const A119: f64 = 2.49360555267965238987089396762e0;
    pub const A1110: f64 = -3.0467644718982195003823669022e0;

    pub const A121: f64 = 2.27331014751653820792359768449e0;
    pub const A124: f64 = -1.05344954667372501984066689879e1;
    pub const A125: f64 = -2.00087205822486249909675718444e0;
    pub const A126: f64 = -1.79589318631187989172765950534e1;
    pub const A127: f64 = 2.79488845294199600508499808837e1;
    pub const A128: f64 = -2.85899827713502369474065508674e0;
    pub const A129: f64 = -8.87285693353062954433549289258e0;
    pub const A1210: f64 = 1.23605671757943030647266201528e1;
    pub const A1211: f64 = 6.43392746015763530355970484046e-1;

    pub const A141: f64 = 5.61675022830479523392909219681e-2;
    pub const A147: f64 = 2.53500210216624811088794765333e-1;
    pub const A148: f64 = -2.46239037470802489917441475441e-1;
    pub const A149: f64 = -1.24191423263816360469010140626e-1;
    pub const A1410: f64 = 1.5329179827876569731206322685e-1;
    pub const A1411: f64 = 8.20105229563468988491666602057e-3;
    pub const A1412: f64 = 7.56789766054569976138603589584e-3;
    pub const A1413: f64 = -8.298e-3;

    pub const A151: f64 = 3.18346481635021405060768473261e-2;
    pub const A156: f64 = 2.83009096723667755288322961402e-2;
    pub const A157: f64 = 5.35419883074385676223797384372e-2;
    pub const A158: f64 = -5.49237485713909884646569340306e-2;
    pub const A1511: f64 = -1.08347328697249322858509316994e-4;
    pub const A1512: f64 = 3.82571090835658412954920192323e-4;
    pub const A1513: f64 = -3.40465008687404560802977114492e-4;
    pub const A1514: f64 = 1.41312443674632500278074618366e-1;

    pub const A161: f64 = -4.28896301583791923408573538692e-1;
    pub const A166: f64 = -4.69762141536116384314449447206e0;
    pub const A167: f64 = 7.68342119606259904184240953878e0;
    pub const A168: f64 = 4.06898981839711007970213554331e0;
    pub const A169: f64 = 3.56727187455281109270669543021e-1;
    pub const A1613: f64 = -1.39902416515901462129418009734e-3;
    pub const A1614: f64 = 2.9475147891527723389556272149e0;
    pub const A1615: f64 = -9.15095847217987001081870187138e0;

    pub const D41: f64 = -0.84289382761090128651353491142e+01;
    pub const D46: f64 = 0.56671495351937776962531783590e+00;
    pub const D47: f64 = -0.30689499459498916912797304727e+01;
    pub const D48: f64 = 0.23846676565120698287728149680e+01;
    pub const D49: f64 = 0.21170345824450282767155149946e+01;
    pub const D410: f64 = -0.87139158377797299206789907490e+00;
    pub const D411: f64 = 0.22404374302607882758541771650e+01;
    pub const D412: f64 = 0.63157877876946881815570249290e+00;
    pub const D413: f64 = -0.88990336451333310820698117400e-01;
    pub const D414: f64 = 0.18148505520854727256656404962e+02;
    pub const D415: f64 = -0.91946323924783554000451984436e+01;
    pub const D416: f64 = -0.44360363875948939664310572000e+01;

    pub const D51: f64 = 0.10427508642579134603413151009e+02;
    pub const D56: f64 = 0.24228349177525818288430175319e+03;
    pub const D57: f64 = 0.16520045171727028198505394887e+03;
    pub const D58: f64 = -0.37454675472269020279518312152e+03;
    pub const D59: f64 = -0.22113666853125306036270938578e+02;
    pub const D510: f64 = 0.77334326684722638389603898808e+01;
    pub const D511: f64 = -0.30674084731089398182061213626e+02;
    pub const D512: f64 = -0.93321305264302278729567221706e+01;
    pub const D513: f64 = 0.15697238121770843886131091075e+02;
    pub const D514: f64 = -0.31139403219565177677282850411e+02;
    pub const D515: f64 = -0.93529243588444783865713862664e+01;
    pub const D516: f64 = 0.35816841486394083752465898540e+02;

    pub const D61: f64 = 0.19985053242002433820987653617e+02;
    pub const D66: f64 = -0.38703730874935176555105901742e+03;
    pub const D67: f64 = -0.18917813819516756882830838328e+03;
    pub const D68: f64 = 0.52780815920542364900561016686e+03;
    pub const D69: f64 = -0.11573902539959630126141871134e+02;
    pub const D610: f64 = 0.68812326946963000169666922661e+01;
    pub const D611: f64 = -0.10006050966910838403183860980e+01;
    pub const D612: f64 = 0.77771377980534432092869265740e+00;
    pub const D613: f64 = -0.27782057523535084065932004339e+01;
    pub const D614: f64 = -0.60196695231264120758267380846e+02;
    pub const D615: f64 = 0.84320405506677161018159903784e+02;
    pub const D616: f64 = 0.11992291136182789328035130030e+02;

    pub const D71: f64 = -0.25693933462703749003312586129e+02;
    pub const D76: f64 = -0.15418974869023643374053993627e+03;
    pub const D77: f64 = -0.23152937917604549567536039109e+03;
    pub const D78: f64 = 0.35763911791061412378285349910e+03;
    pub const D79: f64 = 0.93405324183624310003907691704e+02;
    pub const D710: f64 = -0.37458323136451633156875139351e+02;
    pub const D711: f64 = 0.10409964950896230045147246184e+03;
    pub const D712: f64 = 0.29840293426660503123344363579e+02;
    pub const D713: f64 = -0.43533456590011143754432175058e+02;
    pub const D714: f64 = 0.96324553959188282948394950600e+02;
    pub const D715: f64 = -0.39177261675615439165231486172e+02;
    pub const D716: f64 = -0.14972683625798562581422125276e+03;

    /// Nodes of the 16 stages (0-based).
    pub const C: [f64; 16] = [
        0.0, C2, C3, C4, C5, C6, C7, C8, C9, C10, C11, 1.0, 1.0, C14, C15, C16,
    ];

    /// Rows of the Runge–Kutta matrix as sparse `(column, a_ij)` lists.
    pub const A: [&[(usize, f64)]; 16] = [
        &[],
        &[(0, A21)],
        &[(0, A31), (1, A32)],
        &[(0, A41), (2, A43)],
        &[(0, A51), (2, A53), (3, A54)],
        &[(0, A61), (3, A64), (4, A65)],
        &[(0, A71), (3, A74), (4, A75), (5, A76)],
        &[(0, A81), (3, A84), (4, A85), (5, A86), (6, A87)],
        &[(0, A91), (3, A94), (4, A95), (5, A96), (6, A97), (7, A98)],
        &[
            (0, A101),
            (3, A104),
            (4, A105),
            (5, A106),
            (6, A107),
            (7, A108),
            (8, A109),
        ],
        &[
            (0, A111),
            (3, A114),
            (4, A115),
            (5, A116),
            (6, A117),
            (7, A118),
            (8, A119),
            (9, A1110),
        ],
        &[
            (0, A121),
            (3, A124),
            (4, A125),
            (5, A126),
            (6, A127),
            (7, A128),
            (8, A129),
            (9, A1210),
            (10, A1211),
        ],
        // Stage 12 is the evaluation at the new point: its row is B.
        &[
            (0, B1),
            (5, B6),
            (6, B7),
            (7, B8),
            (8, B9),
            (9, B10),
            (10, B11),
            (11, B12),
        ],
        &[
            (0, A141),
            (6, A147),
            (7, A148),
            (8, A149),
            (9, A1410),
            (10, A1411),
            (11, A1412),
            (12, A1413),
        ],
        &[
            (0, A151),
            (5, A156),
            (6, A157),
            (7, A158),
            (10, A1511),
            (11, A1512),
            (12, A1513),
            (13, A1514),
        ],
        &[
            (0, A161),
            (5, A166),
            (6, A167),
            (7, A168),
            (8, A169),
            (12, A1613),
            (13, A1614),
            (14, A1615),
        ],
    ];

    /// Weights of the 8th-order method (stages 0..=11).
    pub const B: [f64; 12] = [B1, 0.0, 0.0, 0.0, 0.0, B6, B7, B8, B9, B10, B11, B12];

    /// Weights of the 3rd-order estimator (`err3 = h (B - BHH) k`).
    pub const BHH: [f64; 12] = [
        BHH1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, BHH2, 0.0, 0.0, BHH3,
    ];

    /// Weights of the 5th-order error estimate (`err5 = h ER k`).
    pub const ER: [f64; 12] = [
        ER1, 0.0, 0.0, 0.0, 0.0, ER6, ER7, ER8, ER9, ER10, ER11, ER12,
    ];

    /// Dense-output coefficients `d4j .. d7j` over the 16 stages.
    pub const D: [[f64; 16]; 4] = [
        [
            D41, 0.0, 0.0, 0.0, 0.0, D46, D47, D48, D49, D410, D411, D412, D413, D414, D415, D416,
        ],
        [
            D51, 0.0, 0.0, 0.0, 0.0, D56, D57, D58, D59, D510, D511, D512, D513, D514, D515, D516,
        ],
        [
            D61, 0.0, 0.0, 0.0, 0.0, D66, D67, D68, D69, D610, D611, D612, D613, D614, D615, D616,
        ],
        [
            D71, 0.0, 0.0, 0.0, 0.0, D76, D77, D78, D79, D710, D711, D712, D713, D714, D715, D716,
        ],
    ];
}

/// Unit roundoff used by the step-size underflow test (as `UROUND` in
/// `dop853.f`).
pub(crate) const UROUND: f64 = f64::EPSILON;

/// Number of stages kept per step: 12 of the method, the evaluation at the
/// new point, and 3 for the dense output.
pub(crate) const STAGES: usize = 16;

/// Number of dense-output coefficients per component and step.
pub(crate) const DENSE_COEFFS: usize = 8;

#[cfg(test)]
mod tests {
    use super::*;

    // ----- Butcher-tree machinery for the order conditions -----

    /// A rooted tree: its order and its children (indices of smaller
    /// trees, non-increasing).
    struct Tree {
        order: usize,
        children: Vec<usize>,
    }

    /// All rooted trees of order <= `max`, ordered by order.
    fn trees(max: usize) -> Vec<Tree> {
        fn multisets(
            trees: &[Tree],
            remaining: usize,
            max_idx: usize,
            cur: &mut Vec<usize>,
            out: &mut Vec<Vec<usize>>,
        ) {
            if remaining == 0 {
                out.push(cur.clone());
                return;
            }
            for idx in 0..=max_idx {
                if trees[idx].order <= remaining {
                    cur.push(idx);
                    multisets(trees, remaining - trees[idx].order, idx, cur, out);
                    cur.pop();
                }
            }
        }
        let mut ts = vec![Tree {
            order: 1,
            children: vec![],
        }];
        for n in 2..=max {
            let mut out = Vec::new();
            multisets(&ts, n - 1, ts.len() - 1, &mut Vec::new(), &mut out);
            for children in out {
                ts.push(Tree { order: n, children });
            }
        }
        ts
    }

    /// Dense `s x s` Runge–Kutta matrix (first `s` stages).
    fn dense_a(s: usize) -> Vec<Vec<f64>> {
        let mut a = vec![vec![0.0; s]; s];
        for (i, row) in coef::A.iter().enumerate().take(s) {
            for &(j, v) in row.iter() {
                a[i][j] = v;
            }
        }
        a
    }

    /// For each tree, `(Phi(t), gamma(t))` for the first `s` stages.
    fn elementary(ts: &[Tree], s: usize) -> Vec<(Vec<f64>, f64)> {
        let a = dense_a(s);
        let mut out: Vec<(Vec<f64>, f64)> = Vec::new();
        for t in ts {
            let mut phi = vec![1.0; s];
            let mut gamma = t.order as f64;
            for &c in &t.children {
                let (ref pc, gc) = out[c];
                for i in 0..s {
                    let api: f64 = (0..s).map(|j| a[i][j] * pc[j]).sum();
                    phi[i] *= api;
                }
                gamma *= gc;
            }
            out.push((phi, gamma));
        }
        out
    }

    /// Largest `|w . Phi(t) - theta^|t| / gamma(t)|` over trees of each
    /// order `1..=max` (index `order - 1`).
    fn residuals(w: &[f64], theta: f64, max: usize) -> Vec<f64> {
        let ts = trees(max);
        let el = elementary(&ts, w.len());
        let mut res = vec![0.0f64; max];
        for (t, (phi, gamma)) in ts.iter().zip(&el) {
            let lhs: f64 = w.iter().zip(phi).map(|(a, b)| a * b).sum();
            let r = (lhs - theta.powi(t.order as i32) / gamma).abs();
            res[t.order - 1] = res[t.order - 1].max(r);
        }
        res
    }

    #[test]
    fn tree_counts() {
        let ts = trees(9);
        let counts: Vec<usize> = (1..=9)
            .map(|n| ts.iter().filter(|t| t.order == n).count())
            .collect();
        assert_eq!(counts, vec![1, 1, 2, 4, 9, 20, 48, 115, 286]);
    }

    #[test]
    fn row_sums_equal_nodes() {
        for (i, row) in coef::A.iter().enumerate() {
            let sum: f64 = row.iter().map(|&(_, a)| a).sum();
            assert!(
                (sum - coef::C[i]).abs() < 1e-14,
                "row {i}: sum {sum} vs c {}",
                coef::C[i]
            );
            // Explicit: only earlier stages.
            assert!(row.iter().all(|&(j, _)| j < i));
        }
        let sb: f64 = coef::B.iter().sum();
        assert!((sb - 1.0).abs() < 1e-14);
        let sbhh: f64 = coef::BHH.iter().sum();
        assert!((sbhh - 1.0).abs() < 1e-14);
        let ser: f64 = coef::ER.iter().sum();
        assert!(ser.abs() < 1e-14);
    }

    #[test]
    fn eighth_order_conditions_hold_and_ninth_fail() {
        let res = residuals(&coef::B, 1.0, 9);
        for (p, r) in res.iter().enumerate().take(8) {
            assert!(*r < 1e-13, "order {} residual {r:e}", p + 1);
        }
        assert!(res[8] > 1e-7, "order 9 residual {:e}: not order 9", res[8]);
    }

    #[test]
    fn embedded_estimators_have_their_orders() {
        // err5 = h ER k vanishes on all trees of order <= 5 (B - ER is a
        // 5th-order method) but not of order 6.
        let res = residuals(&coef::ER, 0.0, 6);
        let res: Vec<f64> = res; // theta = 0: residual = |ER . Phi|
        for (p, r) in res.iter().enumerate().take(5) {
            assert!(*r < 1e-13, "ER order {} residual {r:e}", p + 1);
        }
        assert!(res[5] > 1e-6, "ER order 6 residual {:e}", res[5]);
        // BHH is a 3rd-order method.
        let res = residuals(&coef::BHH, 1.0, 4);
        for (p, r) in res.iter().enumerate().take(3) {
            assert!(*r < 1e-14, "BHH order {} residual {r:e}", p + 1);
        }
        assert!(res[3] > 1e-6, "BHH order 4 residual {:e}", res[3]);
    }

    /// Weights `w(theta)` on the 16 stages with `u(theta) = y0 + h w . k`.
    fn dense_weights(theta: f64) -> Vec<f64> {
        let s = theta;
        let s1 = 1.0 - s;
        (0..16)
            .map(|i| {
                let b = if i < 12 { coef::B[i] } else { 0.0 };
                let e0 = if i == 0 { 1.0 } else { 0.0 };
                let e12 = if i == 12 { 1.0 } else { 0.0 };
                let r1 = b;
                let r2 = e0 - b;
                let r3 = 2.0 * b - e12 - e0;
                let d = |m: usize| coef::D[m][i];
                let par = d(0) + s * (d(1) + s1 * (d(2) + s * d(3)));
                s * (r1 + s1 * (r2 + s * (r3 + s1 * par)))
            })
            .collect()
    }

    #[test]
    fn dense_output_conditions_of_order_seven() {
        for &theta in &[0.1, 0.25, 0.5, 0.7, 0.9, 1.0] {
            let w = dense_weights(theta);
            let res = residuals(&w, theta, 8);
            for (p, r) in res.iter().enumerate().take(7) {
                assert!(*r < 1e-12, "theta {theta}: order {} residual {r:e}", p + 1);
            }
            if theta < 1.0 {
                assert!(
                    res[7] > 1e-9,
                    "theta {theta}: order 8 residual {:e}",
                    res[7]
                );
            }
        }
    }
}
