//! Eigen-decomposition of the first-order (state-space) form of the linear model,
//! ẋ = A x with x = [δq; δq̇] and A = [[0, I], [−M⁻¹K, −M⁻¹C]]: complex eigenvalues, right eigenvectors V
//! and their inverse W = V⁻¹, through nalgebra's complex Schur decomposition (A = Q T Qᴴ) and
//! back-substitution on the triangular factor.

use nalgebra::{Complex, DMatrix};

use crate::analysis::linear::linearisation::LinearModel;

/// Complex double.
pub type C64 = Complex<f64>;

/// Condition number of V above which the modal FRF is not trusted (a nearly defective system).
pub const MAX_CONDITION: f64 = 1e8;

/// The eigen-decomposition of the state matrix.
#[derive(Debug, Clone)]
pub struct StateEigen {
    /// Eigenvalues λ (rad/s), in the order of the Schur form.
    pub lambda: Vec<C64>,
    /// Right eigenvectors (columns, unit 2-norm), over the state [δq; δq̇ of the massive coordinates]
    /// (2n × 2n when every coordinate has mass).
    pub v: DMatrix<C64>,
    /// V⁻¹.
    pub w: DMatrix<C64>,
    /// ‖V‖₁ ‖V⁻¹‖₁.
    pub condition: f64,
    /// The conjugate pairs (Im λ > 0, Im λ < 0): their eigenvalues and eigenvectors are exact
    /// conjugates. Every other eigenvalue is real, with a real eigenvector.
    pub pairs: Vec<(usize, usize)>,
}

/// The coordinates whose row and column of M are zero (massless series nodes), and the others.
pub(crate) fn mass_partition(lin: &LinearModel) -> (Vec<usize>, Vec<usize>) {
    let n = lin.ndof();
    let massless: Vec<usize> = (0..n)
        .filter(|&i| (0..n).all(|j| lin.m[(i, j)] == 0.0 && lin.m[(j, i)] == 0.0))
        .collect();
    let massive = (0..n).filter(|i| !massless.contains(i)).collect();
    (massless, massive)
}

/// The submatrix of `m` on `rows` × `cols`.
pub(crate) fn pick(m: &DMatrix<f64>, rows: &[usize], cols: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), cols.len(), |i, j| m[(rows[i], cols[j])])
}

/// The state matrix A, or None when the massive block of M is not positive definite or a massless
/// coordinate has no damping.
///
/// Coordinates whose row and column of M are zero (the massless nodes of series elements) have first-order
/// equations C_bb ẋ_b + C_ba v_a + K_b· x = 0; they are solved for ẋ_b and substituted into the massive
/// rows, so the state is x = [δq (all n); δq̇ of the n_a massive coordinates]: n + n_a states, and exactly
/// the usual [δq; δq̇] when every coordinate has mass.
pub fn state_matrix(lin: &LinearModel) -> Option<DMatrix<f64>> {
    let n = lin.ndof();
    let (massless, massive) = mass_partition(lin);
    let first_order: Vec<usize> = (0..n)
        .filter(|&j| (0..n).all(|i| lin.m[(i, j)] == 0.0))
        .collect();
    if first_order != massless || !is_symmetric(&lin.m) {
        // An acceleration feedback (crate::model::actuator) puts q̈ into a first-order row or makes M
        // unsymmetric: the general descriptor form.
        return descriptor_state_matrix(lin, &first_order);
    }
    let (na, nb) = (massive.len(), massless.len());
    let all: Vec<usize> = (0..n).collect();
    // ẋ_b = −C_bb⁻¹ (C_ba v_a + K_b· x) = D_v v_a + D_x x.
    let (dv, dx) = if nb == 0 {
        (DMatrix::zeros(0, na), DMatrix::zeros(0, n))
    } else {
        let cbb = pick(&lin.c, &massless, &massless).lu();
        (
            -cbb.solve(&pick(&lin.c, &massless, &massive))?,
            -cbb.solve(&pick(&lin.k, &massless, &all))?,
        )
    };
    // Massive rows: M_aa v̇_a = −(C_aa v_a + C_ab ẋ_b + K_a· x).
    let cab = pick(&lin.c, &massive, &massless);
    let kx = pick(&lin.k, &massive, &all) + &cab * &dx;
    let cv = pick(&lin.c, &massive, &massive) + &cab * &dv;
    let chol = pick(&lin.m, &massive, &massive).cholesky()?;
    let (mk, mc) = (chol.solve(&kx), chol.solve(&cv));
    let mut a = DMatrix::zeros(n + na, n + na);
    for (ia, &i) in massive.iter().enumerate() {
        a[(i, n + ia)] = 1.0;
    }
    for (ib, &i) in massless.iter().enumerate() {
        for j in 0..n {
            a[(i, j)] = dx[(ib, j)];
        }
        for ja in 0..na {
            a[(i, n + ja)] = dv[(ib, ja)];
        }
    }
    for ia in 0..na {
        for j in 0..n {
            a[(n + ia, j)] = -mk[(ia, j)];
        }
        for ja in 0..na {
            a[(n + ia, n + ja)] = -mc[(ia, ja)];
        }
    }
    Some(a)
}

/// The map B from generalised forces f (M q̈ + C q̇ + K q = f) to the state's rate, ẋ = A x + B f, over the
/// same state as [`state_matrix`]: [0; M⁻¹] when every coordinate has mass; with massless nodes b their
/// rates take C_bb⁻¹ f_b and the massive accelerations M_aa⁻¹ (f_a − C_ab C_bb⁻¹ f_b). None in the
/// descriptor case (acceleration feedback), where the modal FRF is not used.
pub fn input_matrix(lin: &LinearModel) -> Option<DMatrix<f64>> {
    let n = lin.ndof();
    if !is_symmetric(&lin.m) {
        return None;
    }
    let (massless, massive) = mass_partition(lin);
    let na = massive.len();
    let chol = pick(&lin.m, &massive, &massive).cholesky()?;
    let minv = chol.inverse();
    let mut b = DMatrix::zeros(n + na, n);
    for ia in 0..na {
        for ja in 0..na {
            b[(n + ia, massive[ja])] = minv[(ia, ja)];
        }
    }
    if !massless.is_empty() {
        let cbb_inv = pick(&lin.c, &massless, &massless).try_inverse()?;
        let coupling = -(&minv * pick(&lin.c, &massive, &massless) * &cbb_inv);
        for (ib, &i) in massless.iter().enumerate() {
            for (jb, &j) in massless.iter().enumerate() {
                b[(i, j)] = cbb_inv[(ib, jb)];
            }
        }
        for ia in 0..na {
            for (jb, &j) in massless.iter().enumerate() {
                b[(n + ia, j)] = coupling[(ia, jb)];
            }
        }
    }
    Some(b)
}

/// Whether M is symmetric to round-off (the dual-number tangent of a tree's kinetic energy is, up to a
/// few ulps; a controller's acceleration feedback is not).
pub fn is_symmetric(m: &DMatrix<f64>) -> bool {
    let scale = m.amax();
    (m - m.transpose()).amax() <= 1e-12 * scale
}

/// The state matrix over x = [δq; δq̇_a] of any linear model whose first-order coordinates b (zero
/// columns of M) may still have q̈_a in their rows: every row reads M_·a v̇_a + C_·b q̇_b = −K δq − C_·a v_a,
/// one square solve G [v̇_a; q̇_b] = … with G = [M_·a | C_·b]. None when G is singular.
fn descriptor_state_matrix(lin: &LinearModel, first_order: &[usize]) -> Option<DMatrix<f64>> {
    let n = lin.ndof();
    let massive: Vec<usize> = (0..n).filter(|i| !first_order.contains(i)).collect();
    let na = massive.len();
    let g = DMatrix::from_fn(n, n, |i, j| {
        if j < na {
            lin.m[(i, massive[j])]
        } else {
            lin.c[(i, first_order[j - na])]
        }
    });
    let ca = DMatrix::from_fn(n, na, |i, j| lin.c[(i, massive[j])]);
    let lu = g.lu();
    let (p, q) = (lu.solve(&lin.k)?, lu.solve(&ca)?);
    let mut a = DMatrix::zeros(n + na, n + na);
    for (ia, &i) in massive.iter().enumerate() {
        a[(i, n + ia)] = 1.0;
    }
    // Solution row r: v̇_a for r < na, q̇_b after; the state row it fills.
    let target = |r: usize| {
        if r < na {
            n + r
        } else {
            first_order[r - na]
        }
    };
    for r in 0..n {
        for j in 0..n {
            a[(target(r), j)] = -p[(r, j)];
        }
        for ja in 0..na {
            a[(target(r), n + ja)] = -q[(r, ja)];
        }
    }
    Some(a)
}

/// Decomposes A; None when M is singular, the Schur iteration fails or V is singular.
///
/// The real Schur form A = Q T Qᵀ (T quasi-triangular: a 2 × 2 block per complex pair) costs about a
/// quarter of the complex one; its blocks are then triangularised by complex Givens rotations (as
/// MATLAB's `rsf2csf`) for the back-substitution. Each pair's conjugate member is set to the exact
/// conjugate of the member with Im λ > 0 (the state matrix is real), so V⁻¹ follows from one real
/// inverse and the FRF can count each pair once.
pub fn decompose(lin: &LinearModel) -> Option<StateEigen> {
    let a = state_matrix(lin)?;
    let size = a.nrows();
    let schur = nalgebra::Schur::try_new(a, f64::EPSILON, 100 * size.max(10))?;
    let (q, t) = schur.unpack();
    let (u, t, pairs) = complex_schur(&q, &t)?;
    let y = triangular_eigenvectors(&t);
    let mut v = times_upper(&u, &y);
    let mut lambda: Vec<C64> = (0..size).map(|i| t[(i, i)]).collect();
    let mut is_pair = vec![false; size];
    for &(p, c) in &pairs {
        let mut col = v.column(p).into_owned();
        col /= C64::new(col.norm(), 0.0);
        v.set_column(p, &col);
        v.set_column(c, &col.map(|x| x.conj()));
        lambda[c] = lambda[p].conj();
        is_pair[p] = true;
        is_pair[c] = true;
    }
    for k in (0..size).filter(|&k| !is_pair[k]) {
        // A real eigenvalue's eigenvector is real up to the phase the rotations gave it.
        let col = v.column(k);
        let big = col
            .iter()
            .copied()
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))?;
        let phase = big.conj() / big.norm();
        let real = col.map(|x| C64::new((x * phase).re, 0.0));
        let norm = real.norm();
        v.set_column(k, &(real / C64::new(norm, 0.0)));
        lambda[k] = C64::new(lambda[k].re, 0.0);
    }
    let w = inverse_by_pairs(&v, &pairs)?;
    let condition = one_norm(&v) * one_norm(&w);
    Some(StateEigen {
        lambda,
        v,
        w,
        condition,
        pairs,
    })
}

/// (U, Tc, the conjugate pairs' positions): a complex Schur form and where its pairs sit.
type ComplexSchur = (DMatrix<C64>, DMatrix<C64>, Vec<(usize, usize)>);

/// The complex Schur form U Tc Uᴴ of a real Schur form Q T Qᵀ: each 2 × 2 block (a complex pair) is
/// made triangular by a Givens rotation, the eigenvalue with Im λ > 0 first. Also returns each pair's
/// positions (Im λ > 0, its conjugate). None if a block has real eigenvalues (nalgebra splits those).
fn complex_schur(q: &DMatrix<f64>, t: &DMatrix<f64>) -> Option<ComplexSchur> {
    let n = t.nrows();
    let mut u = q.map(|x| C64::new(x, 0.0));
    let mut tc = t.map(|x| C64::new(x, 0.0));
    let mut pairs = Vec::new();
    let mut m = n;
    while m > 1 {
        m -= 1;
        let sub = t[(m, m - 1)];
        if sub == 0.0 {
            continue;
        }
        // The block's eigenvalue with Im > 0, as nalgebra's own formula for the pair.
        let (a, b, c, d) = (t[(m - 1, m - 1)], t[(m - 1, m)], sub, t[(m, m)]);
        let half = 0.5 * (a - d);
        let discr = b * c + half * half;
        if discr >= 0.0 {
            // nalgebra splits a block with real eigenvalues before it returns; never left here.
            return None;
        }
        let lambda = C64::new(0.5 * (a + d), (-discr).sqrt());
        let mu = lambda - C64::new(d, 0.0);
        let r = (mu.norm_sqr() + sub * sub).sqrt();
        let (cs, sn) = (mu / r, sub / r);
        // G = [c̄ s; −s c] from the left on rows m−1, m; Gᴴ = [c −s; s c̄] from the right on columns.
        for j in m - 1..n {
            let (x, y) = (tc[(m - 1, j)], tc[(m, j)]);
            tc[(m - 1, j)] = cs.conj() * x + y * sn;
            tc[(m, j)] = cs * y - x * sn;
        }
        for i in 0..=m {
            let (x, y) = (tc[(i, m - 1)], tc[(i, m)]);
            tc[(i, m - 1)] = x * cs + y * sn;
            tc[(i, m)] = y * cs.conj() - x * sn;
        }
        for i in 0..n {
            let (x, y) = (u[(i, m - 1)], u[(i, m)]);
            u[(i, m - 1)] = x * cs + y * sn;
            u[(i, m)] = y * cs.conj() - x * sn;
        }
        tc[(m, m - 1)] = C64::new(0.0, 0.0);
        pairs.push((m - 1, m));
        m -= 1;
    }
    Some((u, tc, pairs))
}

/// V⁻¹ for a V whose pairs (p, c) are conjugate columns: with V_r = V but the columns p, c replaced by
/// Re v_p, Im v_p (real), V = V_r J where J is the identity but [[1, 1], [j, −j]] on each pair, so
/// V⁻¹ = J⁻¹ V_r⁻¹, rows p, c = ½(a_p ∓ j a_c) for the rows a_p, a_c of the real inverse.
fn inverse_by_pairs(v: &DMatrix<C64>, pairs: &[(usize, usize)]) -> Option<DMatrix<C64>> {
    let mut vr = v.map(|x| x.re);
    for &(p, c) in pairs {
        for i in 0..v.nrows() {
            vr[(i, c)] = v[(i, p)].im;
        }
    }
    let inv = vr.lu().try_inverse()?;
    let mut w = inv.map(|x| C64::new(x, 0.0));
    for &(p, c) in pairs {
        for j in 0..v.ncols() {
            let (ap, ac) = (inv[(p, j)], inv[(c, j)]);
            w[(p, j)] = C64::new(0.5 * ap, -0.5 * ac);
            w[(c, j)] = C64::new(0.5 * ap, 0.5 * ac);
        }
    }
    Some(w)
}

/// U·Y for an upper-triangular Y, skipping the zeros below its diagonal (half the products of `u * y`).
/// Each column is accumulated in the order nalgebra's product uses, and the skipped terms are exact
/// zeros, so the result is the same.
fn times_upper(u: &DMatrix<C64>, y: &DMatrix<C64>) -> DMatrix<C64> {
    let mut v = DMatrix::zeros(u.nrows(), y.ncols());
    for k in 0..y.ncols() {
        let mut col = v.column_mut(k);
        for j in 0..=k {
            col.axpy(y[(j, k)], &u.column(j), C64::new(1.0, 0.0));
        }
    }
    v
}

/// Eigenvectors of an upper-triangular T by back-substitution; near-equal eigenvalues get a tiny
/// perturbation of the divisor (as LAPACK's ztrevc does) instead of a division by zero.
fn triangular_eigenvectors(t: &DMatrix<C64>) -> DMatrix<C64> {
    let n = t.nrows();
    let small = f64::EPSILON * one_norm(t).max(f64::MIN_POSITIVE);
    let mut y = DMatrix::zeros(n, n);
    for k in 0..n {
        let lk = t[(k, k)];
        y[(k, k)] = C64::new(1.0, 0.0);
        for i in (0..k).rev() {
            let mut s = C64::new(0.0, 0.0);
            for j in i + 1..=k {
                s += t[(i, j)] * y[(j, k)];
            }
            let mut d = t[(i, i)] - lk;
            if d.norm_sqr().sqrt() < small {
                d = C64::new(small, 0.0);
            }
            y[(i, k)] = -s / d;
        }
    }
    y
}

/// The largest column sum of moduli. Each modulus is √(re² + im²), not `hypot`: its guard against overflow
/// is not needed for these entries and cost a twentieth of a Monte Carlo batch.
fn one_norm(m: &DMatrix<C64>) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|x| x.norm_sqr().sqrt()).sum::<f64>())
        .fold(0.0, f64::max)
}
