//! Adaptive Dormand–Prince 8(5,3) integration with dense output.
//!
//! This module is an in-house implementation of **DOP853**, the explicit
//! Runge–Kutta method of order 8 by Dormand and Prince (1980) in the form
//! given by E. Hairer, S. P. Nørsett and G. Wanner, *Solving Ordinary
//! Differential Equations I. Nonstiff Problems*, 2nd ed., Springer (1993),
//! Chapter II, and in their Fortran code `dop853.f`:
//!
//! - a 12-stage method of order 8 (the 13th evaluation, at the new point, is
//!   reused as the first stage of the next step: "first same as last");
//! - the error estimate combining the embedded 5th-order and 3rd-order
//!   estimators as in DOP853, `err = err5^2 / sqrt(err5^2 + 0.01 err3^2)`
//!   (in scaled RMS norms with `sc_i = atol + rtol max(|y_i|, |y_new,i|)`);
//! - the step-size controller `h_new = h / clamp(err^(1/8) / safety,
//!   1/fac_max, 1/fac_min)` (no step-size increase right after a rejection),
//!   the initial step size of Hairer's `HINIT`;
//! - the continuous extension of order 7 (dense output), which costs 3
//!   more evaluations per accepted step.
//!
//! The interface is dynamic and slice based: the right-hand side is a
//! closure `f(t, y, dy)` that writes `dy = y'(t)` and may refuse a point by
//! returning `Err(message)` (leaving a domain, approaching a chart
//! singularity); the integration then stops with [`OdeError::Rhs`], which
//! names the time. [`integrate_with`] also calls a hook after every
//! accepted step that may stop the integration ([`Control::Stop`]).
//! Integration backwards in time (`t1 < t0`) is supported everywhere.
//! [`integrate_fixed`] takes equal steps without error control (for
//! convergence studies and for problems whose step is known to be safe).
//!
//! No function of this module panics, whatever its input: invalid input
//! and failures are reported as an [`OdeError`].
//!
//! # Examples
//!
//! ```
//! use lie_core::ode::{self, Options};
//!
//! // The harmonic oscillator x'' = -x from x(0) = 1, x'(0) = 0.
//! let opts = Options { dense: true, ..Options::default() };
//! let sol = ode::integrate(
//!     |_t, y, dy| {
//!         dy[0] = y[1];
//!         dy[1] = -y[0];
//!         Ok(())
//!     },
//!     0.0,
//!     &[1.0, 0.0],
//!     10.0,
//!     &opts,
//! )
//! .unwrap();
//! assert_eq!(sol.t, 10.0);
//! assert!((sol.y[0] - 10f64.cos()).abs() < 1e-9);
//! assert!((sol.y[1] + 10f64.sin()).abs() < 1e-9);
//!
//! // Dense output between the steps (7th-order continuous extension).
//! let y = sol.eval(2.5).unwrap();
//! assert!((y[0] - 2.5f64.cos()).abs() < 1e-9);
//! let samples = sol.sample(4); // t = 0, 2.5, 5, 7.5, 10
//! assert_eq!(samples.len(), 5);
//! assert_eq!(samples[4].0, 10.0);
//!
//! // The right-hand side may refuse a point; the error names the time.
//! let err = ode::integrate(
//!     |t, y, dy| {
//!         if t > 1.0 {
//!             return Err("left the chart".to_string());
//!         }
//!         dy[0] = y[0];
//!         Ok(())
//!     },
//!     0.0,
//!     &[1.0],
//!     2.0,
//!     &Options::default(),
//! )
//! .unwrap_err();
//! assert!(matches!(err, ode::OdeError::Rhs { t, .. } if t > 1.0));
//! ```

/// The DOP853 tableau, as published by Hairer–Nørsett–Wanner (`dop853.f`).
///
/// Stages are numbered from 0 here: stage `s` of the paper is index
/// `s - 1`. Stages 0..=11 form the 8th-order method, stage 12 is the
/// evaluation at the new point (its row is `B`, `c = 1`), stages 13..=15
/// are the extra stages of the dense output.
#[allow(clippy::excessive_precision)]
mod coef {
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
const UROUND: f64 = f64::EPSILON;

/// Number of stages kept per step: 12 of the method, the evaluation at the
/// new point, and 3 for the dense output.
const STAGES: usize = 16;

/// Number of dense-output coefficients per component and step.
const DENSE_COEFFS: usize = 8;

/// Options of the adaptive integrator.
///
/// The defaults are those of `dop853.f` except for the tolerances:
/// `rtol = 1e-10`, `atol = 1e-12`, automatic first step, no step-size
/// limit, `max_steps = 100_000`, no dense output, `safety = 0.9`,
/// `fac_min = 0.333`, `fac_max = 6`.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Relative tolerance (`>= 0`, finite).
    pub rtol: f64,
    /// Absolute tolerance (`>= 0`, finite; `rtol` and `atol` not both 0).
    pub atol: f64,
    /// Magnitude of the first trial step (`> 0`, finite); `None` chooses it
    /// as Hairer's `HINIT` does. The sign is that of `t1 - t0`.
    pub h0: Option<f64>,
    /// Largest step magnitude (`> 0`; `f64::INFINITY` for no limit).
    pub h_max: f64,
    /// Largest number of attempted (accepted or rejected) steps.
    pub max_steps: usize,
    /// Keep the 7th-order dense output (3 extra evaluations per step).
    pub dense: bool,
    /// Safety factor of the step-size controller (in `(0, 1]`).
    pub safety: f64,
    /// Smallest ratio `h_new / h` (in `(0, 1)`).
    pub fac_min: f64,
    /// Largest ratio `h_new / h` (`> 1`, finite).
    pub fac_max: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            rtol: 1e-10,
            atol: 1e-12,
            h0: None,
            h_max: f64::INFINITY,
            max_steps: 100_000,
            dense: false,
            safety: 0.9,
            fac_min: 0.333,
            fac_max: 6.0,
        }
    }
}

/// What the step hook of [`integrate_with`] asks the integrator to do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Go on with the next step.
    Continue,
    /// Stop after this step; [`Solution::stopped`] is then `true`.
    Stop,
}

/// Errors of the integrators. Those raised during the integration name the
/// time where they happened.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OdeError {
    /// A component of the initial state is NaN or infinite.
    #[error("component {index} of the initial state is not finite ({value})")]
    NonFiniteInitialState {
        /// Index of the component.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The initial or final time is NaN or infinite.
    #[error("the time interval [{t0}, {t1}] is not finite")]
    NonFiniteInterval {
        /// Initial time.
        t0: f64,
        /// Final time.
        t1: f64,
    },
    /// A tolerance or controller option is invalid (non-finite, negative,
    /// out of range).
    #[error("invalid option {name} = {value}: it must be {requirement}")]
    InvalidOption {
        /// Name of the option (`rtol`, `atol`, `h0`, `h_max`, `safety`,
        /// `fac_min`, `fac_max`, `steps`).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// The step size became negligible relative to the time (typically
    /// near a finite-time blow-up or a singularity of the equation).
    #[error("step size underflow at t = {t} (h = {h:e})")]
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
        /// The last step size tried.
        h: f64,
    },
    /// More than [`Options::max_steps`] steps were attempted.
    #[error("too many steps: {max_steps} steps attempted, reached t = {t}")]
    TooManySteps {
        /// Time reached.
        t: f64,
        /// The limit.
        max_steps: usize,
    },
    /// The right-hand side returned a NaN or an infinite component. In the
    /// adaptive integrators a non-finite stage first makes the step be
    /// rejected and retried with a smaller step; this error is reported at
    /// the initial point, or when the step size underflows while avoiding
    /// such a point.
    #[error("the derivative is not finite at t = {t} (component {index})")]
    NonFiniteDerivative {
        /// Time of the evaluation.
        t: f64,
        /// First non-finite component.
        index: usize,
    },
    /// The right-hand side refused the point.
    #[error("the right-hand side failed at t = {t}: {message}")]
    Rhs {
        /// Time of the evaluation.
        t: f64,
        /// The message of the right-hand side.
        message: String,
    },
}

/// The result of an integration: final state, statistics, and (when asked
/// for) the dense output.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Final time (`t1`, or the time of the step after which the hook of
    /// [`integrate_with`] stopped the integration).
    pub t: f64,
    /// State at [`Solution::t`].
    pub y: Vec<f64>,
    /// Number of accepted steps.
    pub accepted_steps: usize,
    /// Number of rejected steps (error test failed or non-finite stage).
    pub rejected_steps: usize,
    /// Number of right-hand side evaluations.
    pub evaluations: usize,
    /// Whether the hook of [`integrate_with`] stopped the integration
    /// before `t1`.
    pub stopped: bool,
    dense: Option<Dense>,
}

/// Piecewise polynomial dense output: `times` has one entry more than
/// there are steps; step `i` covers `[times[i], times[i + 1]]`, was taken
/// with step `hs[i]` and has `8 n` coefficients at `coeffs[8 n i ..]`.
#[derive(Debug, Clone, PartialEq)]
struct Dense {
    n: usize,
    times: Vec<f64>,
    hs: Vec<f64>,
    coeffs: Vec<f64>,
    y0: Vec<f64>,
}

impl Dense {
    fn new(t0: f64, y0: &[f64]) -> Self {
        Dense {
            n: y0.len(),
            times: vec![t0],
            hs: Vec::new(),
            coeffs: Vec::new(),
            y0: y0.to_vec(),
        }
    }

    fn eval_into(&self, t: f64, out: &mut [f64]) -> bool {
        let n = self.n;
        if out.len() != n || !t.is_finite() {
            return false;
        }
        let (first, last) = match (self.times.first(), self.times.last()) {
            (Some(&a), Some(&b)) => (a, b),
            _ => return false,
        };
        let (lo, hi) = if first <= last {
            (first, last)
        } else {
            (last, first)
        };
        if t < lo || t > hi {
            return false;
        }
        if self.hs.is_empty() {
            out.copy_from_slice(&self.y0);
            return true;
        }
        let dir = if last >= first { 1.0 } else { -1.0 };
        // Number of breakpoints at or before t in the direction of
        // integration; the step is the one starting at the last of them.
        let idx = self.times.partition_point(|&ti| (ti - t) * dir <= 0.0);
        let step = idx.saturating_sub(1).min(self.hs.len() - 1);
        let s = (t - self.times[step]) / self.hs[step];
        let s1 = 1.0 - s;
        let r = &self.coeffs[DENSE_COEFFS * n * step..DENSE_COEFFS * n * (step + 1)];
        for (i, o) in out.iter_mut().enumerate() {
            let c = |m: usize| r[m * n + i];
            let par = c(4) + s * (c(5) + s1 * (c(6) + s * c(7)));
            *o = c(0) + s * (c(1) + s1 * (c(2) + s * (c(3) + s1 * par)));
        }
        true
    }
}

impl Solution {
    /// Whether the solution carries a dense output ([`Options::dense`]).
    pub fn has_dense_output(&self) -> bool {
        self.dense.is_some()
    }

    /// Initial time of the integration, if the dense output was kept.
    pub fn t_start(&self) -> Option<f64> {
        self.dense.as_ref().and_then(|d| d.times.first().copied())
    }

    /// The state at time `t` from the 7th-order continuous extension of
    /// DOP853 (local error `O(h^8)`; exact at the step points).
    ///
    /// `None` without dense output or when `t` lies outside the interval
    /// integrated (either direction of integration is fine).
    pub fn eval(&self, t: f64) -> Option<Vec<f64>> {
        let d = self.dense.as_ref()?;
        let mut out = vec![0.0; d.n];
        d.eval_into(t, &mut out).then_some(out)
    }

    /// Like [`Solution::eval`], writing into `out`, without allocating.
    /// Returns `false` (and leaves `out` unspecified) without dense output,
    /// when `t` lies outside the interval integrated, or when `out` does
    /// not have the dimension of the state.
    pub fn eval_into(&self, t: f64, out: &mut [f64]) -> bool {
        self.dense.as_ref().is_some_and(|d| d.eval_into(t, out))
    }

    /// `n + 1` equally spaced pairs `(t, y(t))` from the initial to the
    /// final time (both included exactly; for `n = 0` only the initial
    /// point). Empty without dense output.
    pub fn sample(&self, n: usize) -> Vec<(f64, Vec<f64>)> {
        let Some(d) = self.dense.as_ref() else {
            return Vec::new();
        };
        let (Some(&a), Some(&b)) = (d.times.first(), d.times.last()) else {
            return Vec::new();
        };
        let mut out = Vec::with_capacity(n.min(1 << 16) + 1);
        for i in 0..=n {
            let t = if i == 0 {
                a
            } else if i == n {
                b
            } else {
                a + (b - a) * (i as f64 / n as f64)
            };
            let mut y = vec![0.0; d.n];
            if d.eval_into(t, &mut y) {
                out.push((t, y));
            }
        }
        out
    }
}

/// Integrates `y' = f(t, y)` from `(t0, y0)` to `t1` with adaptive steps.
///
/// `f(t, y, dy)` writes the derivative into `dy` (which arrives filled with
/// zeros) and returns `Ok(())`, or refuses the point with `Err(message)`;
/// the integration then stops at once with [`OdeError::Rhs`] naming the
/// time. Every evaluation point counts, including the trial stages of a
/// step that would be rejected and the probe of the initial step size.
/// For a softer refusal, write a NaN into `dy` instead: a step with a
/// non-finite stage is rejected and retried with a smaller step
/// ([`OdeError::NonFiniteDerivative`] is reported only if the step size
/// then underflows).
/// `t1 < t0` integrates backwards; `t1 == t0` returns `y0` at once.
///
/// # Errors
///
/// See [`OdeError`]: invalid input, step-size underflow, too many steps,
/// non-finite derivatives, refusals of the right-hand side.
pub fn integrate<F>(
    f: F,
    t0: f64,
    y0: &[f64],
    t1: f64,
    opts: &Options,
) -> Result<Solution, OdeError>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
{
    integrate_with(f, t0, y0, t1, opts, |_, _| Control::Continue)
}

/// Like [`integrate`], calling `on_step(t, y)` after every accepted step
/// (not at `t0`). When it returns [`Control::Stop`], the integration ends
/// there: the [`Solution`] holds that time and state, `stopped` is set
/// (unless that step reached `t1`), and the dense output covers the
/// interval integrated so far. This is the place to watch, for example,
/// the approach to a chart singularity and re-centre.
///
/// # Errors
///
/// As [`integrate`].
pub fn integrate_with<F, H>(
    mut f: F,
    t0: f64,
    y0: &[f64],
    t1: f64,
    opts: &Options,
    mut on_step: H,
) -> Result<Solution, OdeError>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
    H: FnMut(f64, &[f64]) -> Control,
{
    check_problem(t0, y0, t1)?;
    check_options(opts)?;
    let n = y0.len();
    let mut work = Work::new(n);
    let mut sol = Solution {
        t: t0,
        y: y0.to_vec(),
        accepted_steps: 0,
        rejected_steps: 0,
        evaluations: 0,
        stopped: false,
        dense: opts.dense.then(|| Dense::new(t0, y0)),
    };
    if t0 == t1 {
        return Ok(sol);
    }
    let posneg = if t1 > t0 { 1.0 } else { -1.0 };
    let h_max = opts.h_max.min((t1 - t0).abs());
    let (rtol, atol) = (opts.rtol, opts.atol);

    let mut t = t0;
    let mut y = y0.to_vec();
    // k[0] = f(t0, y0).
    if let Some(index) = work.eval(&mut f, 0, t, &y, &mut sol.evaluations)? {
        return Err(OdeError::NonFiniteDerivative { t, index });
    }
    let mut h = match opts.h0 {
        Some(h0) => posneg * h0.min(h_max),
        None => initial_step(
            &mut f,
            &mut work,
            t,
            &y,
            posneg,
            h_max,
            opts,
            &mut sol.evaluations,
        )?,
    };

    // DOP853 uses no step-size stabilisation (beta = 0).
    let expo = 1.0 / 8.0;
    let mut reject = false;
    // Time and component of the last non-finite stage since the last
    // accepted step: reported if the step size underflows.
    let mut nonfinite: Option<(f64, usize)> = None;
    let mut steps = 0usize;
    loop {
        if steps >= opts.max_steps {
            return Err(OdeError::TooManySteps {
                t,
                max_steps: opts.max_steps,
            });
        }
        if 0.1 * h.abs() <= t.abs() * UROUND || h.abs() < f64::MIN_POSITIVE {
            return Err(match nonfinite {
                Some((t, index)) => OdeError::NonFiniteDerivative { t, index },
                None => OdeError::StepSizeUnderflow { t, h },
            });
        }
        let mut last = false;
        if (t + 1.01 * h - t1) * posneg > 0.0 {
            h = t1 - t;
            last = true;
        }
        steps += 1;

        let mut err = f64::INFINITY;
        let mut bad = work.stages(&mut f, t, &y, h, &mut sol.evaluations)?;
        if bad.is_none() {
            err = work.error_norm(&y, h, rtol, atol);
        }
        let t_new = if last { t1 } else { t + h };
        if bad.is_none() && err <= 1.0 {
            // Evaluation at the new point (first stage of the next step),
            // and the extra stages of the dense output.
            bad = work.eval_new(&mut f, t_new, &mut sol.evaluations)?;
            if bad.is_none() && opts.dense {
                bad = work.dense_stages(&mut f, t, &y, h, &mut sol.evaluations)?;
            }
        }
        if let Some(b) = bad {
            // A non-finite stage: reject and retry with a smaller step.
            nonfinite = Some(b);
            sol.rejected_steps += 1;
            reject = true;
            h *= opts.fac_min;
            continue;
        }
        let fac11 = err.powf(expo);
        let hnew;
        if err <= 1.0 {
            // Accepted step.
            sol.accepted_steps += 1;
            nonfinite = None;
            if let Some(d) = sol.dense.as_mut() {
                work.push_dense(d, &y, h, t_new);
            }
            work.k.swap(0, 12);
            std::mem::swap(&mut y, &mut work.ynew);
            t = t_new;
            if on_step(t, &y) == Control::Stop {
                sol.stopped = !last;
                break;
            }
            if last {
                break;
            }
            let fac = (fac11 / opts.safety).clamp(1.0 / opts.fac_max, 1.0 / opts.fac_min);
            let mut hn = h / fac;
            if hn.abs() > h_max {
                hn = posneg * h_max;
            }
            if reject {
                hn = posneg * hn.abs().min(h.abs());
            }
            reject = false;
            hnew = hn;
        } else {
            // Rejected step.
            hnew = h / (1.0 / opts.fac_min).min(fac11 / opts.safety);
            reject = true;
            sol.rejected_steps += 1;
        }
        h = hnew;
    }
    sol.t = t;
    sol.y = y;
    Ok(sol)
}

/// Integrates `y' = f(t, y)` from `(t0, y0)` to `t1` with `steps` equal
/// steps of DOP853 and no error control; with `dense`, the 7th-order dense
/// output is kept as well.
///
/// # Errors
///
/// Invalid input ([`OdeError::InvalidOption`] with name `steps` when
/// `steps == 0` and `t1 != t0`), non-finite derivatives (at once: there is
/// no step to shrink) and refusals of the right-hand side.
pub fn integrate_fixed<F>(
    mut f: F,
    t0: f64,
    y0: &[f64],
    t1: f64,
    steps: usize,
    dense: bool,
) -> Result<Solution, OdeError>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
{
    check_problem(t0, y0, t1)?;
    let n = y0.len();
    let mut sol = Solution {
        t: t0,
        y: y0.to_vec(),
        accepted_steps: 0,
        rejected_steps: 0,
        evaluations: 0,
        stopped: false,
        dense: dense.then(|| Dense::new(t0, y0)),
    };
    if t0 == t1 {
        return Ok(sol);
    }
    if steps == 0 {
        return Err(OdeError::InvalidOption {
            name: "steps",
            value: 0.0,
            requirement: "at least 1",
        });
    }
    let mut work = Work::new(n);
    let mut y = y0.to_vec();
    let mut t = t0;
    if let Some(index) = work.eval(&mut f, 0, t, &y, &mut sol.evaluations)? {
        return Err(OdeError::NonFiniteDerivative { t, index });
    }
    let span = t1 - t0;
    for i in 1..=steps {
        let t_new = if i == steps {
            t1
        } else {
            t0 + span * (i as f64 / steps as f64)
        };
        let h = t_new - t;
        let mut bad = work.stages(&mut f, t, &y, h, &mut sol.evaluations)?;
        if bad.is_none() {
            bad = work.eval_new(&mut f, t_new, &mut sol.evaluations)?;
        }
        if bad.is_none() && dense {
            bad = work.dense_stages(&mut f, t, &y, h, &mut sol.evaluations)?;
        }
        if let Some((t, index)) = bad {
            return Err(OdeError::NonFiniteDerivative { t, index });
        }
        if let Some(d) = sol.dense.as_mut() {
            work.push_dense(d, &y, h, t_new);
        }
        work.k.swap(0, 12);
        std::mem::swap(&mut y, &mut work.ynew);
        t = t_new;
        sol.accepted_steps += 1;
    }
    sol.t = t;
    sol.y = y;
    Ok(sol)
}

fn check_problem(t0: f64, y0: &[f64], t1: f64) -> Result<(), OdeError> {
    if !t0.is_finite() || !t1.is_finite() {
        return Err(OdeError::NonFiniteInterval { t0, t1 });
    }
    if let Some((index, &value)) = y0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(OdeError::NonFiniteInitialState { index, value });
    }
    Ok(())
}

fn check_options(o: &Options) -> Result<(), OdeError> {
    let bad = |name, value, requirement| {
        Err(OdeError::InvalidOption {
            name,
            value,
            requirement,
        })
    };
    if !(o.rtol.is_finite() && o.rtol >= 0.0) {
        return bad("rtol", o.rtol, "finite and >= 0");
    }
    if !(o.atol.is_finite() && o.atol >= 0.0) {
        return bad("atol", o.atol, "finite and >= 0");
    }
    if o.rtol == 0.0 && o.atol == 0.0 {
        return bad("atol", o.atol, "> 0 when rtol = 0");
    }
    if let Some(h0) = o.h0 {
        if !(h0.is_finite() && h0 > 0.0) {
            return bad("h0", h0, "finite and > 0");
        }
    }
    if o.h_max.is_nan() || o.h_max <= 0.0 {
        return bad("h_max", o.h_max, "> 0");
    }
    if !(o.safety > 0.0 && o.safety <= 1.0) {
        return bad("safety", o.safety, "in (0, 1]");
    }
    if !(o.fac_min > 0.0 && o.fac_min < 1.0) {
        return bad("fac_min", o.fac_min, "in (0, 1)");
    }
    if !(o.fac_max > 1.0 && o.fac_max.is_finite()) {
        return bad("fac_max", o.fac_max, "finite and > 1");
    }
    Ok(())
}

/// Hairer's `HINIT`: a first step from the sizes of `y0`, `f(t0, y0)` and
/// an estimate of the second derivative (one extra evaluation).
#[allow(clippy::too_many_arguments)]
fn initial_step<F>(
    f: &mut F,
    work: &mut Work,
    t: f64,
    y: &[f64],
    posneg: f64,
    h_max: f64,
    opts: &Options,
    nfev: &mut usize,
) -> Result<f64, OdeError>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
{
    let n = y.len().max(1) as f64;
    let scale = |yi: f64| (opts.atol + opts.rtol * yi.abs()).max(f64::MIN_POSITIVE);
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for (&yi, &fi) in y.iter().zip(&work.k[0]) {
        let sk = scale(yi);
        dnf += (fi / sk).powi(2);
        dny += (yi / sk).powi(2);
    }
    let (dnf, dny) = (dnf / n, dny / n);
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 || !(dny / dnf).is_finite() {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max);
    // Explicit Euler step and the difference of the derivatives.
    for ((ti, &yi), &fi) in work.ytmp.iter_mut().zip(y).zip(&work.k[0]) {
        *ti = yi + posneg * h * fi;
    }
    let ytmp = work.ytmp.clone();
    let nonfinite = work.eval(f, 1, t + posneg * h, &ytmp, nfev)?.is_some();
    let mut der2 = 0.0;
    for ((&yi, &f0), &f1) in y.iter().zip(&work.k[0]).zip(&work.k[1]) {
        der2 += ((f1 - f0) / scale(yi)).powi(2);
    }
    let der2 = (der2 / n).sqrt() / h;
    let der12 = der2.max(dnf.sqrt());
    let h1 = if nonfinite || !der12.is_finite() {
        h * 1e-3
    } else if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / 8.0)
    };
    let h = (100.0 * h).min(h1).min(h_max);
    Ok(posneg * h.max(f64::MIN_POSITIVE))
}

/// Stage storage and scratch vectors.
struct Work {
    k: Vec<Vec<f64>>,
    ytmp: Vec<f64>,
    ynew: Vec<f64>,
}

impl Work {
    fn new(n: usize) -> Self {
        Work {
            k: vec![vec![0.0; n]; STAGES],
            ytmp: vec![0.0; n],
            ynew: vec![0.0; n],
        }
    }

    /// `k[s] = f(t, y)`; `Ok(Some(i))` if component `i` is not finite.
    fn eval<F>(
        &mut self,
        f: &mut F,
        s: usize,
        t: f64,
        y: &[f64],
        nfev: &mut usize,
    ) -> Result<Option<usize>, OdeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
    {
        let out = &mut self.k[s];
        out.fill(0.0);
        *nfev += 1;
        f(t, y, out).map_err(|message| OdeError::Rhs { t, message })?;
        Ok(out.iter().position(|v| !v.is_finite()))
    }

    /// `k[12] = f(t_new, ynew)`; the time and component if not finite.
    fn eval_new<F>(
        &mut self,
        f: &mut F,
        t_new: f64,
        nfev: &mut usize,
    ) -> Result<Option<(f64, usize)>, OdeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
    {
        let ynew = std::mem::take(&mut self.ynew);
        let r = self.eval(f, 12, t_new, &ynew, nfev);
        self.ynew = ynew;
        Ok(r?.map(|i| (t_new, i)))
    }

    /// `ytmp = y + h sum_j a_sj k_j` for stage `s`.
    fn stage_state(&mut self, s: usize, y: &[f64], h: f64) {
        let row = coef::A[s];
        for (i, (ti, &yi)) in self.ytmp.iter_mut().zip(y).enumerate() {
            let mut acc = 0.0;
            for &(j, a) in row {
                acc += a * self.k[j][i];
            }
            *ti = yi + h * acc;
        }
    }

    /// Evaluates stages `range` at `t + c_s h`; the first non-finite stage
    /// is returned as `(time, component)`.
    fn run_stages<F>(
        &mut self,
        f: &mut F,
        range: std::ops::Range<usize>,
        t: f64,
        y: &[f64],
        h: f64,
        nfev: &mut usize,
    ) -> Result<Option<(f64, usize)>, OdeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
    {
        for s in range {
            self.stage_state(s, y, h);
            let ts = t + coef::C[s] * h;
            if let Some(i) = self.ytmp.iter().position(|v| !v.is_finite()) {
                return Ok(Some((ts, i)));
            }
            let ytmp = std::mem::take(&mut self.ytmp);
            let r = self.eval(f, s, ts, &ytmp, nfev);
            self.ytmp = ytmp;
            if let Some(i) = r? {
                return Ok(Some((ts, i)));
            }
        }
        Ok(None)
    }

    /// Stages 1..=11 of a step from `(t, y)` with `k[0] = f(t, y)`, and the
    /// 8th-order solution in `ynew`.
    fn stages<F>(
        &mut self,
        f: &mut F,
        t: f64,
        y: &[f64],
        h: f64,
        nfev: &mut usize,
    ) -> Result<Option<(f64, usize)>, OdeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
    {
        if let Some(bad) = self.run_stages(f, 1..12, t, y, h, nfev)? {
            return Ok(Some(bad));
        }
        // Row 12 of A is B.
        self.stage_state(12, y, h);
        std::mem::swap(&mut self.ytmp, &mut self.ynew);
        Ok(self
            .ynew
            .iter()
            .position(|v| !v.is_finite())
            .map(|i| (t + h, i)))
    }

    /// The three extra stages of the dense output (needs `k[12]`).
    fn dense_stages<F>(
        &mut self,
        f: &mut F,
        t: f64,
        y: &[f64],
        h: f64,
        nfev: &mut usize,
    ) -> Result<Option<(f64, usize)>, OdeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), String>,
    {
        self.run_stages(f, 13..16, t, y, h, nfev)
    }

    /// DOP853's error measure of the step just computed (`<= 1`: accept).
    fn error_norm(&self, y: &[f64], h: f64, rtol: f64, atol: f64) -> f64 {
        let n = y.len();
        if n == 0 {
            return 0.0;
        }
        let mut err5 = 0.0;
        let mut err3 = 0.0;
        for (i, (&yi, &yn)) in y.iter().zip(&self.ynew).enumerate() {
            let sk = (atol + rtol * yi.abs().max(yn.abs())).max(f64::MIN_POSITIVE);
            let mut e3 = 0.0;
            let mut e5 = 0.0;
            for j in 0..12 {
                let kj = self.k[j][i];
                e3 += (coef::B[j] - coef::BHH[j]) * kj;
                e5 += coef::ER[j] * kj;
            }
            err3 += (e3 / sk).powi(2);
            err5 += (e5 / sk).powi(2);
        }
        let mut deno = err5 + 0.01 * err3;
        if deno <= 0.0 {
            deno = 1.0;
        }
        let err = h.abs() * err5 * (1.0 / (n as f64 * deno)).sqrt();
        if err.is_nan() { f64::INFINITY } else { err }
    }

    /// Appends the dense-output coefficients of the accepted step from
    /// `(t, y)` of size `h` ending at `t_new` (`ynew`, `k[12]` and, for
    /// the dense output, `k[13..16]` are set).
    fn push_dense(&self, d: &mut Dense, y: &[f64], h: f64, t_new: f64) {
        let n = y.len();
        let base = d.coeffs.len();
        d.coeffs.resize(base + DENSE_COEFFS * n, 0.0);
        let r = &mut d.coeffs[base..];
        for i in 0..n {
            let ydiff = self.ynew[i] - y[i];
            let bspl = h * self.k[0][i] - ydiff;
            r[i] = y[i];
            r[n + i] = ydiff;
            r[2 * n + i] = bspl;
            r[3 * n + i] = ydiff - h * self.k[12][i] - bspl;
            for (m, dm) in coef::D.iter().enumerate() {
                let mut acc = 0.0;
                for (j, &dj) in dm.iter().enumerate() {
                    if dj != 0.0 {
                        acc += dj * self.k[j][i];
                    }
                }
                r[(4 + m) * n + i] = h * acc;
            }
        }
        d.times.push(t_new);
        d.hs.push(h);
    }
}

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

    // ----- Numerical tests -----

    type Rhs = fn(f64, &[f64], &mut [f64]) -> Result<(), String>;

    fn decay(_t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), String> {
        dy[0] = -y[0];
        Ok(())
    }

    fn cos_growth(t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), String> {
        dy[0] = t.cos() * y[0];
        Ok(())
    }

    fn oscillator(_t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), String> {
        dy[0] = y[1];
        dy[1] = -y[0];
        Ok(())
    }

    fn max_diff(a: &[f64], b: &[f64]) -> f64 {
        assert_eq!(a.len(), b.len());
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    }

    /// The test problems with exact solutions: (name, rhs, y0, exact).
    /// A test problem: name, right-hand side, initial state, exact solution.
    type Problem = (&'static str, Rhs, Vec<f64>, fn(f64) -> Vec<f64>);

    fn problems() -> Vec<Problem> {
        vec![
            ("y' = -y", decay, vec![1.0], |t| vec![(-t).exp()]),
            ("y' = cos(t) y", cos_growth, vec![1.0], |t| {
                vec![t.sin().exp()]
            }),
            ("harmonic oscillator", oscillator, vec![1.0, 0.0], |t| {
                vec![t.cos(), -t.sin()]
            }),
        ]
    }

    /// `y_k' = t^k` for `k = 0..=8` from `y(t0) = 0`.
    fn monomials(t: f64, _y: &[f64], dy: &mut [f64]) -> Result<(), String> {
        for (k, d) in dy.iter_mut().enumerate() {
            *d = t.powi(k as i32);
        }
        Ok(())
    }

    fn monomial_exact(t0: f64, t: f64) -> Vec<f64> {
        (0..9)
            .map(|k| (t.powi(k + 1) - t0.powi(k + 1)) / f64::from(k + 1))
            .collect()
    }

    #[test]
    fn fixed_steps_are_exact_on_polynomials_of_degree_seven() {
        let (t0, t1) = (0.5, 3.0);
        // Three big steps (h = 5/6).
        let sol = integrate_fixed(monomials, t0, &[0.0; 9], t1, 3, true).unwrap();
        let exact = monomial_exact(t0, t1);
        for k in 0..=7 {
            let rel = (sol.y[k] - exact[k]).abs() / exact[k].abs();
            assert!(rel < 1e-14, "y' = t^{k}: relative error {rel:e}");
        }
        // t^8 needs order 9: not exact.
        let rel = (sol.y[8] - exact[8]).abs() / exact[8].abs();
        assert!(rel > 1e-9, "y' = t^8 should not be exact ({rel:e})");
        // Backwards as well.
        let back = integrate_fixed(monomials, t1, &exact, t0, 3, false).unwrap();
        for k in 0..=7 {
            assert!(
                back.y[k].abs() < 1e-12 * exact[k].abs(),
                "back t^{k}: {}",
                back.y[k]
            );
        }
        // A general polynomial of degree 7 in a scalar equation.
        let p = |t: f64| {
            [3.0, -2.0, 0.5, 1.25, -0.75, 0.3, -0.2, 0.125]
                .iter()
                .rev()
                .fold(0.0, |acc, c| acc * t + c)
        };
        let big_p = |t: f64| {
            [3.0, -2.0, 0.5, 1.25, -0.75, 0.3, -0.2, 0.125]
                .iter()
                .enumerate()
                .map(|(k, c)| c * t.powi(k as i32 + 1) / (k as f64 + 1.0))
                .sum::<f64>()
        };
        let sol = integrate_fixed(
            |t, _y, dy| {
                dy[0] = p(t);
                Ok(())
            },
            -1.0,
            &[2.0],
            2.0,
            2,
            false,
        )
        .unwrap();
        let exact = 2.0 + big_p(2.0) - big_p(-1.0);
        assert!(
            (sol.y[0] - exact).abs() < 1e-13 * exact.abs(),
            "{} vs {exact}",
            sol.y[0]
        );
    }

    #[test]
    fn dense_output_is_exact_on_polynomials_of_degree_seven_in_y() {
        // y' = t^k, k <= 6: y has degree <= 7, reproduced by the order-7
        // continuous extension; k = 7 is not.
        let (t0, t1) = (0.25, 2.25);
        let sol = integrate_fixed(monomials, t0, &[0.0; 9], t1, 2, true).unwrap();
        let mut worst_k7: f64 = 0.0;
        for i in 0..=40 {
            let t = t0 + (t1 - t0) * f64::from(i) / 40.0;
            let y = sol.eval(t).unwrap();
            let ex = monomial_exact(t0, t);
            for k in 0..=6 {
                let err = (y[k] - ex[k]).abs();
                assert!(err < 1e-13 * (1.0 + ex[k].abs()), "t^{k} at {t}: {err:e}");
            }
            worst_k7 = worst_k7.max((y[7] - ex[7]).abs());
        }
        assert!(
            worst_k7 > 1e-9,
            "t^7 should not be exact in the dense output"
        );
    }

    /// log2 of the ratios of successive errors at `t1` under step halving.
    fn observed_orders(
        f: Rhs,
        y0: &[f64],
        exact: fn(f64) -> Vec<f64>,
        t1: f64,
        ns: &[usize],
    ) -> Vec<f64> {
        let errs: Vec<f64> = ns
            .iter()
            .map(|&n| {
                let sol = integrate_fixed(f, 0.0, y0, t1, n, false).unwrap();
                max_diff(&sol.y, &exact(t1))
            })
            .collect();
        errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
    }

    #[test]
    fn measured_order_is_eight() {
        let cases: [(usize, f64, &[usize]); 3] = [
            (0, 10.0, &[5, 10, 20, 40]),
            (1, 10.0, &[10, 20, 40]),
            (2, 20.0, &[20, 40, 80, 160]),
        ];
        let probs = problems();
        for (p, t1, ns) in cases {
            let (name, f, ref y0, exact) = probs[p];
            let orders = observed_orders(f, y0, exact, t1, ns);
            for q in &orders {
                assert!((q - 8.0).abs() < 0.8, "{name}: observed orders {orders:?}");
            }
        }
    }

    #[test]
    fn dense_output_has_order_seven() {
        // Local errors of one step from the exact value: O(h^9) at the end
        // of the step (order 8), O(h^8) inside it (continuous extension of
        // order 7).
        let (t0, theta) = (0.3f64, 0.5);
        let mut end = Vec::new();
        let mut mid = Vec::new();
        for h in [0.4, 0.2, 0.1] {
            let y0 = [t0.sin().exp()];
            let sol = integrate_fixed(cos_growth, t0, &y0, t0 + h, 1, true).unwrap();
            end.push((sol.y[0] - (t0 + h).sin().exp()).abs());
            let tm = t0 + theta * h;
            mid.push((sol.eval(tm).unwrap()[0] - tm.sin().exp()).abs());
        }
        let q = |e: &[f64]| -> Vec<f64> { e.windows(2).map(|w| (w[0] / w[1]).log2()).collect() };
        let (qe, qm) = (q(&end), q(&mid));
        for o in &qe {
            // About 8.6 here (9 asymptotically): clearly above the 8 of the
            // dense output.
            assert!(
                *o > 8.4 && *o < 9.9,
                "local order at the end {qe:?} ({end:?})"
            );
        }
        for o in &qm {
            assert!(
                (o - 8.0).abs() < 0.4,
                "local order of the dense output {qm:?} ({mid:?})"
            );
        }
        // Globally, at midpoints of fixed steps, the dense error decays like
        // h^8 as well.
        let (_, f, y0, exact) = problems().swap_remove(2);
        let errs: Vec<f64> = [20usize, 40, 80]
            .iter()
            .map(|&n| {
                let sol = integrate_fixed(f, 0.0, &y0, 20.0, n, true).unwrap();
                let h = 20.0 / n as f64;
                (0..n)
                    .map(|i| {
                        let t = (i as f64 + 0.5) * h;
                        max_diff(&sol.eval(t).unwrap(), &exact(t))
                    })
                    .fold(0.0, f64::max)
            })
            .collect();
        for w in errs.windows(2) {
            let o = (w[0] / w[1]).log2();
            assert!((o - 8.0).abs() < 0.8, "global dense order {o} ({errs:?})");
        }
    }

    #[test]
    fn adaptive_oscillator_is_accurate() {
        let sol = integrate(oscillator, 0.0, &[1.0, 0.0], 20.0, &Options::default()).unwrap();
        assert_eq!(sol.t, 20.0);
        let err = max_diff(&sol.y, &[20f64.cos(), -20f64.sin()]);
        assert!(err < 1e-8, "error {err:e}");
        assert!(sol.accepted_steps < 200, "{} steps", sol.accepted_steps);
        // 12 evaluations per step plus the first two (f(t0) and HINIT).
        assert_eq!(
            sol.evaluations,
            2 + 12 * sol.accepted_steps + 11 * sol.rejected_steps
        );
    }

    #[test]
    fn tolerance_proportionality() {
        // On the oscillator the global error follows the tolerance closely
        // (about 3 tol here); on y' = cos(t) y it stays within 100 tol.
        let mut last = f64::INFINITY;
        for tol in [1e-6, 1e-8, 1e-10, 1e-12, 1e-13] {
            let opts = Options {
                rtol: tol,
                atol: tol,
                ..Options::default()
            };
            let sol = integrate(oscillator, 0.0, &[1.0, 0.0], 20.0, &opts).unwrap();
            let err = max_diff(&sol.y, &[20f64.cos(), -20f64.sin()]);
            assert!(
                err < 10.0 * tol && err > 0.1 * tol,
                "tol {tol:e}: error {err:e}"
            );
            assert!(err < last, "tol {tol:e}: error {err:e} not below {last:e}");
            last = err;
            let sol = integrate(cos_growth, 0.0, &[1.0], 10.0, &opts).unwrap();
            let err = (sol.y[0] - 10f64.sin().exp()).abs();
            assert!(err < 100.0 * tol, "tol {tol:e}: error {err:e}");
        }
    }

    fn arenstorf(_t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), String> {
        let mu = 0.012277471;
        let mup = 1.0 - mu;
        let d1 = ((y[0] + mu).powi(2) + y[1].powi(2)).powf(1.5);
        let d2 = ((y[0] - mup).powi(2) + y[1].powi(2)).powf(1.5);
        dy[0] = y[2];
        dy[1] = y[3];
        dy[2] = y[0] + 2.0 * y[3] - mup * (y[0] + mu) / d1 - mu * (y[0] - mup) / d2;
        dy[3] = y[1] - 2.0 * y[2] - mup * y[1] / d1 - mu * y[1] / d2;
        Ok(())
    }

    #[test]
    #[allow(clippy::excessive_precision)] // the published initial value and period
    fn arenstorf_orbit_closes() {
        let y0 = [0.994, 0.0, 0.0, -2.00158510637908252240537862224];
        let period = 17.0652165601579625588917206249;
        let opts = Options {
            rtol: 1e-12,
            atol: 1e-12,
            ..Options::default()
        };
        let sol = integrate(arenstorf, 0.0, &y0, period, &opts).unwrap();
        let err = max_diff(&sol.y[..2], &y0[..2]);
        assert!(err < 1e-6, "orbit does not close: {err:e}");
        assert!(sol.accepted_steps < 1000, "{} steps", sol.accepted_steps);
        // At the default tolerances, with dense output.
        let opts = Options {
            dense: true,
            ..Options::default()
        };
        let sol = integrate(arenstorf, 0.0, &y0, period, &opts).unwrap();
        assert!(max_diff(&sol.y[..2], &y0[..2]) < 1e-4);
        assert!(sol.accepted_steps < 1000, "{} steps", sol.accepted_steps);
        assert_eq!(sol.sample(100).len(), 101);
    }

    #[test]
    fn van_der_pol_runs() {
        let vdp = |_t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), String> {
            let mu = 5.0;
            dy[0] = y[1];
            dy[1] = mu * (1.0 - y[0] * y[0]) * y[1] - y[0];
            Ok(())
        };
        let sol = integrate(vdp, 0.0, &[2.0, 0.0], 30.0, &Options::default()).unwrap();
        assert!(sol.accepted_steps < 5000, "{} steps", sol.accepted_steps);
        let fine = Options {
            rtol: 1e-13,
            atol: 1e-13,
            ..Options::default()
        };
        let reference = integrate(vdp, 0.0, &[2.0, 0.0], 30.0, &fine).unwrap();
        let err = max_diff(&sol.y, &reference.y);
        assert!(err < 1e-6, "difference to the fine solution {err:e}");
    }

    #[test]
    fn dense_output_is_accurate_between_steps() {
        let opts = Options {
            dense: true,
            ..Options::default()
        };
        let sol = integrate(oscillator, 0.0, &[1.0, 0.0], 20.0, &opts).unwrap();
        assert!(sol.has_dense_output());
        assert_eq!(sol.t_start(), Some(0.0));
        // 15 evaluations per accepted step with the dense output.
        assert_eq!(
            sol.evaluations,
            2 + 15 * sol.accepted_steps + 11 * sol.rejected_steps
        );
        let d = sol.dense.as_ref().unwrap();
        let mut worst: f64 = 0.0;
        for w in d.times.windows(2) {
            for theta in [0.25, 0.5, 0.75] {
                let t = w[0] + theta * (w[1] - w[0]);
                let y = sol.eval(t).unwrap();
                worst = worst.max(max_diff(&y, &[t.cos(), -t.sin()]));
            }
            // Continuous at the step points.
            let y = sol.eval(w[1]).unwrap();
            assert!(max_diff(&y, &[w[1].cos(), -w[1].sin()]) < 1e-8);
        }
        assert!(worst < 1e-8, "dense error {worst:e}");
        let samples = sol.sample(400);
        assert_eq!(samples.len(), 401);
        assert_eq!(samples[0].0, 0.0);
        assert_eq!(samples[400].0, 20.0);
        for (t, y) in &samples {
            assert!(max_diff(y, &[t.cos(), -t.sin()]) < 1e-8);
        }
        // Outside the interval, or a wrong dimension: nothing.
        assert!(sol.eval(-1e-9).is_none());
        assert!(sol.eval(20.0 + 1e-9).is_none());
        assert!(sol.eval(f64::NAN).is_none());
        let mut out = [0.0; 3];
        assert!(!sol.eval_into(1.0, &mut out));
        let mut out = [0.0; 2];
        assert!(sol.eval_into(1.0, &mut out));
        assert!(max_diff(&out, &[1f64.cos(), -1f64.sin()]) < 1e-8);
        // Without dense output.
        let plain = integrate(oscillator, 0.0, &[1.0, 0.0], 1.0, &Options::default()).unwrap();
        assert!(!plain.has_dense_output());
        assert!(plain.eval(0.5).is_none());
        assert!(plain.sample(10).is_empty());
        assert_eq!(plain.t_start(), None);
    }

    #[test]
    fn integrates_backwards() {
        let grow = |_t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), String> {
            dy[0] = y[0];
            Ok(())
        };
        let e2 = 2f64.exp();
        let opts = Options {
            dense: true,
            ..Options::default()
        };
        let sol = integrate(grow, 2.0, &[e2], 0.0, &opts).unwrap();
        assert_eq!(sol.t, 0.0);
        assert!((sol.y[0] - 1.0).abs() < 1e-9, "{}", sol.y[0]);
        let y = sol.eval(1.0).unwrap();
        assert!((y[0] - 1f64.exp()).abs() < 1e-9);
        assert!(sol.eval(2.5).is_none());
        assert!(sol.eval(-0.5).is_none());
        let s = sol.sample(2);
        assert_eq!(
            s.iter().map(|p| p.0).collect::<Vec<_>>(),
            vec![2.0, 1.0, 0.0]
        );
        // Oscillator forth and back.
        let fwd = integrate(oscillator, 0.0, &[1.0, 0.0], 20.0, &Options::default()).unwrap();
        let back = integrate(oscillator, 20.0, &fwd.y, 0.0, &Options::default()).unwrap();
        assert!(max_diff(&back.y, &[1.0, 0.0]) < 1e-8);
        // Fixed steps backwards.
        let fixed = integrate_fixed(grow, 2.0, &[e2], 0.0, 40, true).unwrap();
        assert!((fixed.y[0] - 1.0).abs() < 1e-12);
        assert!((fixed.eval(0.3).unwrap()[0] - 0.3f64.exp()).abs() < 1e-10);
    }

    #[test]
    fn h_max_and_h0_are_respected() {
        let opts = Options {
            h_max: 0.1,
            h0: Some(1e-3),
            dense: true,
            ..Options::default()
        };
        let sol = integrate(oscillator, 0.0, &[1.0, 0.0], 20.0, &opts).unwrap();
        let d = sol.dense.as_ref().unwrap();
        assert!((d.hs[0] - 1e-3).abs() < 1e-18);
        assert!(d.hs.iter().all(|h| h.abs() <= 0.1 + 1e-15));
        assert!(sol.accepted_steps >= 200);
    }

    #[test]
    fn trivial_interval_and_empty_state() {
        let sol = integrate(
            oscillator,
            1.0,
            &[1.0, 2.0],
            1.0,
            &Options {
                dense: true,
                ..Options::default()
            },
        )
        .unwrap();
        assert_eq!(
            (sol.t, sol.y.clone(), sol.evaluations),
            (1.0, vec![1.0, 2.0], 0)
        );
        assert_eq!(sol.eval(1.0), Some(vec![1.0, 2.0]));
        assert_eq!(sol.sample(3).len(), 4);
        let none = |_t: f64, _y: &[f64], _dy: &mut [f64]| -> Result<(), String> { Ok(()) };
        let sol = integrate(none, 0.0, &[], 5.0, &Options::default()).unwrap();
        assert_eq!(sol.t, 5.0);
        assert!(sol.y.is_empty());
        let sol = integrate_fixed(none, 0.0, &[], 5.0, 3, true).unwrap();
        assert_eq!(sol.t, 5.0);
        assert_eq!(sol.eval(2.0), Some(vec![]));
    }

    #[test]
    fn hook_stops_the_integration() {
        let opts = Options {
            dense: true,
            ..Options::default()
        };
        let mut calls = 0;
        let sol = integrate_with(oscillator, 0.0, &[1.0, 0.0], 20.0, &opts, |t, y| {
            calls += 1;
            assert!(t > 0.0);
            if y[0] < 0.0 {
                Control::Stop
            } else {
                Control::Continue
            }
        })
        .unwrap();
        assert!(sol.stopped);
        assert_eq!(calls, sol.accepted_steps);
        assert!(
            sol.t > std::f64::consts::FRAC_PI_2 && sol.t < 4.0,
            "{}",
            sol.t
        );
        assert!(sol.y[0] < 0.0);
        assert!(max_diff(&sol.y, &[sol.t.cos(), -sol.t.sin()]) < 1e-9);
        assert!(sol.eval(sol.t).is_some());
        assert!(sol.eval(sol.t + 0.01).is_none());
        // Stopping on the step that reaches t1 is not an early stop.
        let sol = integrate_with(oscillator, 0.0, &[1.0, 0.0], 1.0, &opts, |t, _| {
            if t == 1.0 {
                Control::Stop
            } else {
                Control::Continue
            }
        })
        .unwrap();
        assert!(!sol.stopped);
        assert_eq!(sol.t, 1.0);
        // Not stopped: a full run with the hook always continuing.
        let sol = integrate_with(oscillator, 0.0, &[1.0, 0.0], 2.0, &opts, |_, _| {
            Control::Continue
        })
        .unwrap();
        assert!(!sol.stopped);
        assert_eq!(sol.t, 2.0);
    }

    // ----- Error paths -----

    #[test]
    fn rejects_invalid_input() {
        let o = Options::default();
        let e = integrate(oscillator, 0.0, &[1.0, f64::NAN], 1.0, &o).unwrap_err();
        assert!(
            matches!(e, OdeError::NonFiniteInitialState { index: 1, .. }),
            "{e}"
        );
        assert!(e.to_string().contains("component 1"), "{e}");
        let e = integrate_fixed(oscillator, 0.0, &[f64::INFINITY, 0.0], 1.0, 3, false).unwrap_err();
        assert!(
            matches!(e, OdeError::NonFiniteInitialState { index: 0, .. }),
            "{e}"
        );
        let e = integrate(oscillator, 0.0, &[1.0, 0.0], f64::NAN, &o).unwrap_err();
        assert!(matches!(e, OdeError::NonFiniteInterval { .. }), "{e}");
        let e = integrate(oscillator, f64::NEG_INFINITY, &[1.0, 0.0], 0.0, &o).unwrap_err();
        assert!(matches!(e, OdeError::NonFiniteInterval { .. }), "{e}");
        let cases: Vec<(Options, &str)> = vec![
            (
                Options {
                    rtol: f64::NAN,
                    ..o.clone()
                },
                "rtol",
            ),
            (
                Options {
                    rtol: -1e-3,
                    ..o.clone()
                },
                "rtol",
            ),
            (
                Options {
                    atol: f64::INFINITY,
                    ..o.clone()
                },
                "atol",
            ),
            (
                Options {
                    atol: -1.0,
                    ..o.clone()
                },
                "atol",
            ),
            (
                Options {
                    atol: 0.0,
                    rtol: 0.0,
                    ..o.clone()
                },
                "atol",
            ),
            (
                Options {
                    h0: Some(0.0),
                    ..o.clone()
                },
                "h0",
            ),
            (
                Options {
                    h0: Some(f64::NAN),
                    ..o.clone()
                },
                "h0",
            ),
            (
                Options {
                    h_max: 0.0,
                    ..o.clone()
                },
                "h_max",
            ),
            (
                Options {
                    h_max: f64::NAN,
                    ..o.clone()
                },
                "h_max",
            ),
            (
                Options {
                    safety: 1.5,
                    ..o.clone()
                },
                "safety",
            ),
            (
                Options {
                    fac_min: 1.0,
                    ..o.clone()
                },
                "fac_min",
            ),
            (
                Options {
                    fac_max: f64::INFINITY,
                    ..o.clone()
                },
                "fac_max",
            ),
        ];
        for (opts, which) in cases {
            let e = integrate(oscillator, 0.0, &[1.0, 0.0], 1.0, &opts).unwrap_err();
            match &e {
                OdeError::InvalidOption { name, .. } => assert_eq!(*name, which, "{e}"),
                _ => panic!("expected InvalidOption({which}), got {e}"),
            }
            assert!(e.to_string().contains(which));
        }
        let e = integrate_fixed(oscillator, 0.0, &[1.0, 0.0], 1.0, 0, false).unwrap_err();
        assert!(
            matches!(e, OdeError::InvalidOption { name: "steps", .. }),
            "{e}"
        );
    }

    #[test]
    fn rhs_error_names_the_time() {
        let refuse = |t: f64, _y: &[f64], dy: &mut [f64]| -> Result<(), String> {
            if t > 1.5 {
                return Err(format!("chart singularity near t = {t}"));
            }
            dy[0] = 1.0;
            Ok(())
        };
        for e in [
            integrate(refuse, 0.0, &[0.0], 3.0, &Options::default()).unwrap_err(),
            integrate_fixed(refuse, 0.0, &[0.0], 3.0, 7, false).unwrap_err(),
        ] {
            match &e {
                OdeError::Rhs { t, message } => {
                    assert!(*t > 1.5 && *t <= 3.0, "{e}");
                    assert!(message.contains("chart singularity"));
                }
                _ => panic!("expected Rhs, got {e}"),
            }
            assert!(e.to_string().contains("t = "), "{e}");
        }
        // Refusal at the very first point.
        let e = integrate(
            |_, _, _| Err("no".into()),
            0.25,
            &[0.0],
            3.0,
            &Options::default(),
        )
        .unwrap_err();
        assert_eq!(
            e,
            OdeError::Rhs {
                t: 0.25,
                message: "no".into()
            }
        );
    }

    #[test]
    fn too_many_steps() {
        let opts = Options {
            max_steps: 5,
            ..Options::default()
        };
        let e = integrate(oscillator, 0.0, &[1.0, 0.0], 100.0, &opts).unwrap_err();
        match e {
            OdeError::TooManySteps { t, max_steps } => {
                assert_eq!(max_steps, 5);
                assert!(t > 0.0 && t < 100.0, "{t}");
            }
            _ => panic!("expected TooManySteps, got {e}"),
        }
    }

    #[test]
    fn step_size_underflow_at_finite_escape() {
        // y' = y^2, y(0) = 1: y = 1 / (1 - t) escapes at t = 1.
        let square = |_t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), String> {
            dy[0] = y[0] * y[0];
            Ok(())
        };
        let e = integrate(square, 0.0, &[1.0], 2.0, &Options::default()).unwrap_err();
        match e {
            OdeError::StepSizeUnderflow { t, h } => {
                assert!((t - 1.0).abs() < 1e-6, "{t}");
                assert!(h.abs() < 1e-12, "{h}");
            }
            _ => panic!("expected StepSizeUnderflow, got {e}"),
        }
        // Backwards from y(0) = -1: y = -1 / (1 + t) escapes at t = -1.
        let e = integrate(square, 0.0, &[-1.0], -2.0, &Options::default()).unwrap_err();
        assert!(
            matches!(e, OdeError::StepSizeUnderflow { t, .. } if (t + 1.0).abs() < 1e-6),
            "{e}"
        );
    }

    #[test]
    fn non_finite_derivative() {
        // At the initial point.
        let nan = |_t: f64, _y: &[f64], dy: &mut [f64]| -> Result<(), String> {
            dy[1] = f64::NAN;
            Ok(())
        };
        let e = integrate(nan, 0.5, &[1.0, 0.0], 1.0, &Options::default()).unwrap_err();
        assert_eq!(e, OdeError::NonFiniteDerivative { t: 0.5, index: 1 });
        let e = integrate_fixed(nan, 0.5, &[1.0, 0.0], 1.0, 4, false).unwrap_err();
        assert_eq!(e, OdeError::NonFiniteDerivative { t: 0.5, index: 1 });
        // Later: the derivative is NaN beyond t = 0.5.
        let sqrt = |t: f64, _y: &[f64], dy: &mut [f64]| -> Result<(), String> {
            dy[0] = 1.0;
            dy[1] = if t > 0.5 { f64::NAN } else { 1.0 };
            Ok(())
        };
        let e = integrate_fixed(sqrt, 0.0, &[0.0, 0.0], 1.0, 3, false).unwrap_err();
        assert!(
            matches!(e, OdeError::NonFiniteDerivative { t, index: 1 } if t > 0.5 && t < 0.7),
            "{e}"
        );
        // The adaptive integrator shrinks its steps towards t = 0.5 and
        // reports the non-finite derivative there.
        let e = integrate(sqrt, 0.0, &[0.0, 0.0], 1.0, &Options::default()).unwrap_err();
        assert!(
            matches!(e, OdeError::NonFiniteDerivative { t, index: 1 } if (t - 0.5).abs() < 1e-9),
            "{e}"
        );
    }

    #[test]
    fn non_finite_trial_stages_are_rejected_not_fatal() {
        // y' = -sqrt(y) ... defined for y >= 0 only: y = (1 - t/2)^2 reaches
        // 0 at t = 2; trial stages that overshoot below zero give NaN and
        // are retried. Stop before the root.
        let f = |_t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), String> {
            dy[0] = -y[0].sqrt();
            Ok(())
        };
        let opts = Options {
            h0: Some(1.9),
            ..Options::default()
        };
        let sol = integrate(f, 0.0, &[1.0], 1.9, &opts).unwrap();
        assert!(sol.rejected_steps >= 1);
        assert!((sol.y[0] - 0.05f64.powi(2)).abs() < 1e-9, "{}", sol.y[0]);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        #[test]
        fn never_panics(
            y0 in proptest::collection::vec(proptest::num::f64::ANY, 0..3),
            t0 in proptest::num::f64::ANY,
            t1 in proptest::num::f64::ANY,
            rtol in proptest::num::f64::ANY,
            atol in proptest::num::f64::ANY,
            h0 in proptest::option::of(proptest::num::f64::ANY),
            h_max in proptest::num::f64::ANY,
            dense in proptest::bool::ANY,
            steps in 0usize..5,
        ) {
            let f = |t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), String> {
                for (d, v) in dy.iter_mut().zip(y) {
                    *d = v * v - t;
                }
                Ok(())
            };
            let opts = Options { rtol, atol, h0, h_max, max_steps: 500, dense, ..Options::default() };
            if let Ok(sol) = integrate(f, t0, &y0, t1, &opts) {
                let _ = sol.eval(0.5 * (t0 + t1));
                let _ = sol.sample(3);
            }
            let _ = integrate_fixed(f, t0, &y0, t1, steps, dense);
        }
    }
}
