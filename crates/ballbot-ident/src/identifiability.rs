//! Which parameters, or combinations of them, the data determine: the singular value decomposition
//! of the scaled sensitivity matrix S = d r / d ln p (residuals weighted as in the fit), and the
//! analytic invariances of the planar model that explain its null directions.
//!
//! A vertical plane of eq. 5 reads, with a = J_k/r_k^2 + J_w/r_w^2 + M_k + M_b, m = M_b l,
//! c = J_w r_k/r_w^2, d = J_b + M_b l^2 + J_w r_k^2/r_w^2:
//! ```text
//! a y'' + (m cos th - c) th'' - m sin th th'^2 + B_vk y' = (G / r_w) psi''
//! (m cos th - c) y'' + d th'' - m g sin th           = -(G r_k / r_w) psi''
//! ```
//! Multiplying both rows by one factor lambda changes no solution, so (a, m, c, d, B_vk, G) and
//! lambda (a, m, c, d, B_vk, G) give the same response. With the masses known this is the curve
//! J_w -> lambda J_w, G -> lambda G, B_vk -> lambda B_vk, l -> lambda l,
//! J_k -> lambda J_k + (lambda - 1)(M_k + M_b) r_k^2, J_b -> lambda J_b + lambda (1 - lambda) M_b l^2,
//! whose tangent in ln p at lambda = 1 is [1 + (M_k+M_b) r_k^2/J_k, 1 - M_b l^2/J_b, 1, 1, 1, 1]
//! over (J_k, J_b, J_w, G, B_vk, l). Both vertical planes share it (with G_x and G_y). The data
//! determine only the five ratios a/G, m/G, c/G, d/G and B_vk/G of each plane (the entries of A and B
//! and the nonlinear terms), so one parameter must be fixed from outside, e.g. l from CAD. The heading
//! plane depends on Q_z G_z only: ln G_z - ln Q_z is its null direction.

use crate::fit::Evaluator;
use crate::param::Param;
use crate::plane::PlaneModel;
use ballbot_model::model::Params;
use nalgebra::{DMatrix, DVector};

/// The SVD of the scaled sensitivity matrix over a parameter list.
#[derive(Clone, Debug)]
pub struct Identifiability {
    pub params: Vec<Param>,
    /// Singular values of S / sigma, largest first; with noise scaling, 1 / s_k is the standard
    /// error of the combination directions[k] . ln p (a relative error).
    pub singular_values: Vec<f64>,
    /// Right singular vectors (unit, in ln p), matching `singular_values`.
    pub directions: Vec<DVector<f64>>,
    /// Noise level sigma used for the scaling; `None` for unscaled sensitivities.
    pub sigma: Option<f64>,
}

impl Identifiability {
    /// s_k / s_max.
    pub fn relative_singular_values(&self) -> Vec<f64> {
        let smax = self.singular_values.first().copied().unwrap_or(0.0);
        self.singular_values
            .iter()
            .map(|s| if smax > 0.0 { s / smax } else { 0.0 })
            .collect()
    }

    /// Combinations the data do not determine: directions with s_k / s_max below `tol` and, when
    /// the singular values are noise-scaled, those with a relative standard error 1 / s_k above 1
    /// (undetermined to within a factor e; a less accurate Jacobian, such as finite differences,
    /// leaves an exact invariance at some 1e-6 of s_max rather than at rounding level).
    pub fn null_directions(&self, tol: f64) -> Vec<DVector<f64>> {
        let scaled = self.sigma.is_some();
        self.relative_singular_values()
            .iter()
            .zip(&self.singular_values)
            .zip(&self.directions)
            .filter(|((r, s), _)| **r < tol || (scaled && **s < 1.0))
            .map(|(_, v)| v.clone())
            .collect()
    }

    /// "0.62 ln J_w + 0.61 ln G_x - ..." with the components above 0.05 in size.
    pub fn describe(&self, v: &DVector<f64>) -> String {
        let mut terms: Vec<(f64, &str)> = v
            .iter()
            .zip(&self.params)
            .filter(|(c, _)| c.abs() >= 0.05)
            .map(|(c, q)| (*c, q.name()))
            .collect();
        terms.sort_by(|a, b| b.0.abs().total_cmp(&a.0.abs()));
        let sign = if terms.first().is_some_and(|t| t.0 < 0.0) {
            -1.0
        } else {
            1.0
        };
        terms
            .iter()
            .enumerate()
            .map(|(i, (c, n))| {
                let c = c * sign;
                if i == 0 {
                    format!("{c:.2} ln {n}")
                } else if c < 0.0 {
                    format!(" - {:.2} ln {n}", -c)
                } else {
                    format!(" + {c:.2} ln {n}")
                }
            })
            .collect()
    }
}

/// SVD of the sensitivity matrix of `ev`'s residuals to ln p over `params` at `p`, divided by the
/// residual noise level `sigma` if given (then singular values are information in relative units).
pub fn analyze(
    ev: &Evaluator,
    p: &Params,
    params: &[Param],
    sigma: Option<f64>,
) -> Identifiability {
    let s = ev.log_jacobian(p, params);
    let svd = s.svd(false, true);
    let mut pairs: Vec<(f64, DVector<f64>)> = match &svd.v_t {
        Some(vt) => (0..svd.singular_values.len())
            .map(|k| (svd.singular_values[k], vt.row(k).transpose()))
            .collect(),
        None => Vec::new(),
    };
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
    let sigma = sigma.filter(|s| *s > 0.0);
    let div = sigma.unwrap_or(1.0);
    Identifiability {
        params: params.to_vec(),
        singular_values: pairs.iter().map(|(s, _)| s / div).collect(),
        directions: pairs.into_iter().map(|(_, v)| v).collect(),
        sigma,
    }
}

/// The analytic scaling direction of the vertical planes (see the module doc) over `params`, unit
/// length, in ln p. Parameters outside the family (G_z, Q_z) get 0.
pub fn vertical_scaling_direction(p: &Params, params: &[Param]) -> DVector<f64> {
    let mass = p.m_k + p.m_b;
    let v = DVector::from_iterator(
        params.len(),
        params.iter().map(|q| match q {
            Param::Jk => 1.0 + mass * p.r_k * p.r_k / p.j_k,
            Param::Jb => 1.0 - p.m_b * p.l * p.l / p.j_b,
            Param::Jw | Param::Gx | Param::Gy | Param::Bvk | Param::L => 1.0,
            Param::Gz | Param::Qz => 0.0,
        }),
    );
    let n = v.norm();
    if n > 0.0 {
        v / n
    } else {
        v
    }
}

/// The heading plane's null direction ln G_z - ln Q_z over `params`, unit length.
pub fn heading_direction(params: &[Param]) -> DVector<f64> {
    let v = DVector::from_iterator(
        params.len(),
        params.iter().map(|q| match q {
            Param::Gz => 1.0,
            Param::Qz => -1.0,
            _ => 0.0,
        }),
    );
    let n = v.norm();
    if n > 0.0 {
        v / n
    } else {
        v
    }
}

/// |cos| of the angle between two directions.
pub fn alignment(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    let d = a.norm() * b.norm();
    if d > 0.0 {
        (a.dot(b) / d).abs()
    } else {
        0.0
    }
}

/// A combination of parameters the data determine.
#[derive(Clone, Debug, PartialEq)]
pub struct Invariant {
    pub name: String,
    pub unit: &'static str,
    pub value: f64,
}

/// The identifiable combinations of a plane at `p`: for a vertical plane a/G, m/G, c/G, d/G,
/// B_vk/G (module doc), for the heading Q_z G_z.
pub fn invariants(p: &Params, plane: PlaneModel) -> Vec<Invariant> {
    let inv = |name: &str, unit, value| Invariant {
        name: format!("{name} [{}]", plane.name()),
        unit,
        value,
    };
    match plane {
        PlaneModel::Heading => vec![inv("Q_z G_z", "-", p.q_z * p.g_z)],
        _ => {
            let g = if plane == PlaneModel::Yz {
                p.g_x
            } else {
                p.g_y
            };
            let rw2 = p.r_w * p.r_w;
            let a = p.j_k / (p.r_k * p.r_k) + p.j_w / rw2 + p.m_k + p.m_b;
            let m = p.m_b * p.l;
            let c = p.j_w * p.r_k / rw2;
            let d = p.j_b + p.m_b * p.l * p.l + p.j_w * p.r_k * p.r_k / rw2;
            vec![
                inv("a/G", "1/m2", a / g),
                inv("M_b l/G", "1/m", m / g),
                inv("J_w r_k/(r_w2 G)", "1/m", c / g),
                inv("d/G", "-", d / g),
                inv("B_vk/G", "1/(m.s)", p.b_vk / g),
            ]
        }
    }
}

/// Standard errors of the invariants of `plane` by the delta method: gradient (central differences
/// in the free parameters) times the covariance of the free parameters.
pub fn invariant_std_errors(
    p: &Params,
    plane: PlaneModel,
    free: &[Param],
    cov: &DMatrix<f64>,
) -> Vec<f64> {
    let base = invariants(p, plane);
    let n = free.len();
    let mut grads = vec![vec![0.0; n]; base.len()];
    for (j, &q) in free.iter().enumerate() {
        let v = q.get(p);
        let h = 1e-6 * v.abs().max(1e-12);
        let mut pp = *p;
        q.set(&mut pp, v + h);
        let mut pm = *p;
        q.set(&mut pm, v - h);
        let (a, b) = (invariants(&pp, plane), invariants(&pm, plane));
        for i in 0..base.len() {
            grads[i][j] = (a[i].value - b[i].value) / (2.0 * h);
        }
    }
    grads
        .iter()
        .map(|g| {
            let mut s = 0.0;
            for i in 0..n {
                for j in 0..n {
                    if g[i] != 0.0 && g[j] != 0.0 {
                        s += g[i] * cov[(i, j)] * g[j];
                    }
                }
            }
            s.max(0.0).sqrt()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use ballbot_model::model::linear::vertical_plane;

    /// Moving along the analytic curve leaves A and B of eq. 25 unchanged: the scaling is exact.
    #[test]
    fn scaling_curve_leaves_the_linear_model_unchanged() {
        let p = Params::default();
        for lambda in [0.8, 1.25] {
            let mut q = p;
            q.j_w *= lambda;
            q.g_x *= lambda;
            q.b_vk *= lambda;
            q.l *= lambda;
            q.j_k = lambda * p.j_k + (lambda - 1.0) * (p.m_k + p.m_b) * p.r_k * p.r_k;
            q.j_b = lambda * p.j_b + lambda * (1.0 - lambda) * p.m_b * p.l * p.l;
            let (a0, b0) = vertical_plane(&p, p.g_x);
            let (a1, b1) = vertical_plane(&q, q.g_x);
            assert!((a0 - a1).abs().max() < 1e-10, "{a0} {a1}");
            assert!((b0 - b1).abs().max() < 1e-10);
            let (i0, i1) = (
                invariants(&p, PlaneModel::Yz),
                invariants(&q, PlaneModel::Yz),
            );
            for (x, y) in i0.iter().zip(&i1) {
                assert!(
                    (x.value - y.value).abs() < 1e-12 * x.value.abs().max(1.0),
                    "{}",
                    x.name
                );
            }
        }
    }

    #[test]
    fn tangent_matches_the_curve() {
        let p = Params::default();
        let params = [
            Param::Jk,
            Param::Jb,
            Param::Jw,
            Param::Gx,
            Param::Bvk,
            Param::L,
        ];
        let v = vertical_scaling_direction(&p, &params);
        let lambda: f64 = 1.0 + 1e-6;
        let jk = lambda * p.j_k + (lambda - 1.0) * (p.m_k + p.m_b) * p.r_k * p.r_k;
        let jb = lambda * p.j_b + lambda * (1.0 - lambda) * p.m_b * p.l * p.l;
        let d = DVector::from_vec(vec![
            (jk / p.j_k).ln(),
            (jb / p.j_b).ln(),
            lambda.ln(),
            lambda.ln(),
            lambda.ln(),
            lambda.ln(),
        ]);
        assert!(alignment(&v, &d) > 1.0 - 1e-9);
        assert!((v.norm() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn heading_direction_and_description() {
        let params = [Param::Gz, Param::Qz, Param::L];
        let v = heading_direction(&params);
        assert!((v[0] - v[1].abs()).abs() < 1e-12 && v[2] == 0.0);
        let id = Identifiability {
            params: params.to_vec(),
            singular_values: vec![1.0],
            directions: vec![v.clone()],
            sigma: None,
        };
        assert_eq!(id.describe(&v), "0.71 ln G_z - 0.71 ln Q_z");
    }
}
