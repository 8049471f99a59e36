//! Splitting a world matrix into the transforms glTF can express.
//!
//! glTF nodes and EXT_mesh_gpu_instancing hold translation, rotation and
//! scale (TRS). A placement's matrix is TRS when its 3x3 part has orthogonal
//! columns; non-uniform scale under a rotation (the paper's Fig. 2 has it)
//! gives shear, which TRS cannot hold. Every 3x3 matrix is
//! `U * diag(sigma) * Vt` (its singular value decomposition) with rotations
//! U and Vt, so a sheared placement becomes a TRS `(t, U, sigma)` applied to
//! the mesh turned by `Vt` — exact, and expressible in glTF.

use glam::{DMat3, DVec3, Mat4, Quat, Vec3};

/// Columns count as orthogonal when |ci . cj| <= this * |ci| |cj|.
const ORTHOGONAL: f64 = 1e-5;

/// A matrix as glTF can carry it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Decomposed {
    /// `T(translation) * R(rotation) * S(scale)`.
    Trs { translation: Vec3, rotation: Quat, scale: Vec3 },
    /// `T(translation) * R(rotation) * S(scale) * R(pre_rotation)`.
    Sheared { translation: Vec3, rotation: Quat, scale: Vec3, pre_rotation: Quat },
}

impl Decomposed {
    /// The matrix this stands for.
    pub fn to_mat4(&self) -> Mat4 {
        match *self {
            Decomposed::Trs { translation, rotation, scale } => {
                Mat4::from_scale_rotation_translation(scale, rotation, translation)
            }
            Decomposed::Sheared { translation, rotation, scale, pre_rotation } => {
                Mat4::from_scale_rotation_translation(scale, rotation, translation) * Mat4::from_quat(pre_rotation)
            }
        }
    }
}

/// Decomposes an affine matrix (last row 0, 0, 0, 1).
pub fn decompose(m: &Mat4) -> Decomposed {
    let translation = m.w_axis.truncate();
    let a = linear_part(m);
    if has_orthogonal_columns(a) {
        let (scale, rotation, _) = m.to_scale_rotation_translation();
        return Decomposed::Trs { translation, rotation: rotation.normalize(), scale };
    }
    let (u, sigma, v) = svd(a);
    Decomposed::Sheared {
        translation,
        rotation: Quat::from_mat3(&u.as_mat3()).normalize(),
        scale: sigma.as_vec3(),
        pre_rotation: Quat::from_mat3(&v.transpose().as_mat3()).normalize(),
    }
}

/// Whether [`decompose`] gives [`Decomposed::Trs`] for `m`: its 3x3 part
/// has orthogonal columns. Far cheaper than the decomposition, for callers
/// that only need to know which form a matrix takes.
pub fn is_trs(m: &Mat4) -> bool {
    has_orthogonal_columns(linear_part(m))
}

/// The matrix's 3x3 part, in double precision.
fn linear_part(m: &Mat4) -> DMat3 {
    DMat3::from_cols(m.x_axis.truncate().as_dvec3(), m.y_axis.truncate().as_dvec3(), m.z_axis.truncate().as_dvec3())
}

fn has_orthogonal_columns(a: DMat3) -> bool {
    let cols = [a.x_axis, a.y_axis, a.z_axis];
    (0..3).all(|i| ((i + 1)..3).all(|j| cols[i].dot(cols[j]).abs() <= ORTHOGONAL * cols[i].length() * cols[j].length()))
}

/// `a = u * diag(sigma) * v^T` with `u`, `v` rotations (det +1); a negative
/// determinant of `a` shows as a negative last singular value.
fn svd(a: DMat3) -> (DMat3, DVec3, DMat3) {
    let (values, v) = symmetric_eigen(a.transpose() * a);
    let v = canonical_right_rotation(values, v);
    let mut sigma = values.map(|l| l.max(0.0).sqrt());
    let av = a * v;
    let mut u_cols = [av.x_axis, av.y_axis, av.z_axis];
    for (i, col) in u_cols.iter_mut().enumerate() {
        let s = sigma[i];
        *col = if s > 1e-300 { *col / s } else { DVec3::ZERO };
    }
    // A zero singular value leaves a column undefined: complete the basis.
    if sigma.z <= 1e-300 {
        u_cols[2] = u_cols[0].cross(u_cols[1]).normalize_or_zero();
    }
    let mut u = DMat3::from_cols(u_cols[0], u_cols[1], u_cols[2]);
    if u.determinant() < 0.0 {
        u.z_axis = -u.z_axis;
        sigma.z = -sigma.z;
    }
    (u, sigma, v)
}

/// Makes V depend only on the geometry, not on rounding: placements that
/// need the same turn then get bit-for-bit the same one and can share a
/// mesh. Each column gets the sign that makes its largest component
/// positive; where two singular values are equal (a uniform scale in a
/// plane: any basis of that plane would do) the plane's basis is built
/// from the one distinct column. Finally V is made right-handed.
fn canonical_right_rotation(values: DVec3, v: DMat3) -> DMat3 {
    let same = |a: f64, b: f64| (a - b).abs() <= 2e-4 * a.abs().max(b.abs());
    let signed = |c: DVec3| {
        let largest = if c.x.abs() >= c.y.abs() && c.x.abs() >= c.z.abs() {
            c.x
        } else if c.y.abs() >= c.z.abs() {
            c.y
        } else {
            c.z
        };
        if largest < 0.0 { -c } else { c }
    };
    let basis_around = |unique: DVec3| {
        let helper = if unique.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
        let a = (helper - unique * helper.dot(unique)).normalize();
        (a, unique.cross(a))
    };
    let (s01, s12) = (same(values.x, values.y), same(values.y, values.z));
    let mut v = if s01 && !s12 {
        let unique = signed(v.z_axis);
        let (a, b) = basis_around(unique);
        DMat3::from_cols(a, b, unique)
    } else if s12 && !s01 {
        let unique = signed(v.x_axis);
        let (a, b) = basis_around(unique);
        DMat3::from_cols(unique, a, b)
    } else {
        DMat3::from_cols(signed(v.x_axis), signed(v.y_axis), signed(v.z_axis))
    };
    if v.determinant() < 0.0 {
        v.z_axis = -v.z_axis;
    }
    v
}

/// Eigenvalues (descending) and eigenvectors (columns) of a symmetric 3x3
/// matrix, by cyclic Jacobi rotations.
fn symmetric_eigen(m: DMat3) -> (DVec3, DMat3) {
    let mut a = m.to_cols_array_2d();
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _sweep in 0..32 {
        let off = a[0][1].powi(2) + a[0][2].powi(2) + a[1][2].powi(2);
        let scale = a[0][0].powi(2) + a[1][1].powi(2) + a[2][2].powi(2);
        if off <= 1e-30 * scale.max(1e-300) {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q].abs() < 1e-300 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            // a <- J^T a J, v <- v J (column-major: a[col][row], symmetric anyway).
            for column in &mut a {
                let (akp, akq) = (column[p], column[q]);
                column[p] = c * akp - s * akq;
                column[q] = s * akp + c * akq;
            }
            let (column_p, column_q) = (a[p], a[q]);
            for k in 0..3 {
                a[p][k] = c * column_p[k] - s * column_q[k];
                a[q][k] = s * column_p[k] + c * column_q[k];
            }
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    // v[row][col] holds eigenvector `col`; sort by eigenvalue, descending.
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| a[j][j].total_cmp(&a[i][i]));
    let values = DVec3::new(a[order[0]][order[0]], a[order[1]][order[1]], a[order[2]][order[2]]);
    let column = |c: usize| DVec3::new(v[0][c], v[1][c], v[2][c]);
    (values, DMat3::from_cols(column(order[0]), column(order[1]), column(order[2])))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::vec3;

    fn assert_round_trip(m: Mat4) -> Decomposed {
        let d = decompose(&m);
        let back = d.to_mat4();
        let tolerance = 1e-5 * m.to_cols_array().iter().fold(1.0f32, |a, v| a.max(v.abs()));
        assert!(back.abs_diff_eq(m, tolerance), "\n{m}\n{back}\n{d:?}");
        d
    }

    #[test]
    fn trs_matrices_stay_trs() {
        let m =
            Mat4::from_scale_rotation_translation(vec3(0.2, 0.4, 0.2), Quat::from_rotation_y(0.7), vec3(1.0, 2.0, 3.0));
        assert!(matches!(assert_round_trip(m), Decomposed::Trs { .. }));
        let mirrored = Mat4::from_scale(vec3(-1.0, 2.0, 1.0));
        assert!(matches!(assert_round_trip(mirrored), Decomposed::Trs { .. }));
        assert!(is_trs(&m) && is_trs(&mirrored));
    }

    #[test]
    fn shear_is_exact_as_trs_times_a_pre_rotation() {
        // Non-uniform scale, then a rotation inside it: the paper's Fig. 2 case.
        let m =
            Mat4::from_scale(vec3(0.2, 0.4, 0.2)) * Mat4::from_rotation_z(0.785) * Mat4::from_scale(Vec3::splat(0.3));
        let sheared = Mat4::from_translation(vec3(1.0, -2.0, 0.5)) * Mat4::from_rotation_x(1.1) * m;
        let d = assert_round_trip(sheared);
        assert!(matches!(d, Decomposed::Sheared { .. }));
        assert!(!is_trs(&sheared));
        // A strong stretch, a mirror, and a rank-deficient matrix.
        assert_round_trip(
            Mat4::from_scale(vec3(30.0, 1.0, 0.1)) * Mat4::from_rotation_x(0.3) * Mat4::from_rotation_y(1.2),
        );
        assert_round_trip(Mat4::from_scale(vec3(-0.5, 1.0, 2.0)) * Mat4::from_rotation_z(0.4));
        let flat = Mat4::from_scale(vec3(1.0, 0.0, 2.0)) * Mat4::from_rotation_z(0.4);
        assert_round_trip(flat);
    }
}
