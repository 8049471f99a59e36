//! Turning a document selection (numbers that may be expressions) into the
//! core's [`Selection`].

use glam::Vec3;
use greeble::{Axes, DEFAULT_EDGE_ANGLE, Face, Facing, MAX_SELECTION_POINTS, Selection};

use crate::document::{FacingParam, SelectionParam};
use crate::expr::Num;
use crate::problem::ProblemKind;
use crate::validate::count_from;

/// The core selection, with `eval` giving each number's value; a problem
/// comes back as its kind and words.
pub fn resolve(
    selection: &SelectionParam,
    eval: impl Fn(&Num) -> Result<f64, (ProblemKind, String)>,
) -> Result<Selection, (ProblemKind, String)> {
    let count = |what: &str, n: &Num| -> Result<u32, (ProblemKind, String)> {
        count_from(eval(n)?, MAX_SELECTION_POINTS).map_err(|e| (ProblemKind::BadCount, format!("{what}: {e}")))
    };
    let number = |what: &str, n: &Num| -> Result<f32, (ProblemKind, String)> {
        let v = eval(n)?;
        if v.is_finite() {
            Ok(v as f32)
        } else {
            Err((ProblemKind::NotFinite, format!("{what} is {v}, not a finite number")))
        }
    };
    let optional = |n: &Option<Num>, what: &str, default: f32| n.as_ref().map_or(Ok(default), |n| number(what, n));
    let resolve_facing = |f: &FacingParam| -> Result<Facing, (ProblemKind, String)> {
        let direction = Vec3::from_array(f.direction.map(|c| c as f32));
        if !direction.is_finite() || direction.length_squared() == 0.0 {
            return Err((ProblemKind::NotFinite, "facing: the direction must be a finite, non-zero vector".into()));
        }
        Ok(Facing { direction: direction.normalize(), max_angle: number("facing max_angle", &f.max_angle)? })
    };
    Ok(match selection {
        SelectionParam::Centre => Selection::Centre,
        SelectionParam::FaceRight => Selection::face(Face::Right),
        SelectionParam::FaceLeft => Selection::face(Face::Left),
        SelectionParam::FaceUp => Selection::face(Face::Up),
        SelectionParam::FaceDown => Selection::face(Face::Down),
        SelectionParam::FaceFront => Selection::face(Face::Front),
        SelectionParam::FaceBack => Selection::face(Face::Back),
        SelectionParam::CubeFaces { axes } => Selection::cube_faces(Axes::parse(axes).ok_or_else(|| {
            (ProblemKind::BadAxes, format!("cube_faces axes `{axes}` must be distinct letters from `xyz`"))
        })?),
        SelectionParam::CylinderLoop { n, h } => Selection::cylinder_loop(count("n", n)?, number("h", h)?),
        SelectionParam::SphereLoop { n, p } => Selection::sphere_loop(count("n", n)?, number("p", p)?),
        SelectionParam::Grid { face, n, m } => {
            let (n, m) = (count("n", n)?, count("m", m)?);
            if n as u64 * m as u64 > MAX_SELECTION_POINTS {
                let message =
                    format!("the grid has {} points; at most {MAX_SELECTION_POINTS} are allowed", n as u64 * m as u64);
                return Err((ProblemKind::BadCount, message));
            }
            Selection::Grid { face: *face, n, m }
        }
        SelectionParam::Row { axis, n } => Selection::Row { axis: *axis, n: count("n", n)? },
        SelectionParam::Scatter { n, spacing, facing } => Selection::Scatter {
            n: count("n", n)?,
            spacing: optional(spacing, "spacing", 0.0)?,
            facing: facing.as_ref().map(&resolve_facing).transpose()?,
        },
        SelectionParam::Faces { facing, min_area } => Selection::Faces {
            facing: facing.as_ref().map(&resolve_facing).transpose()?,
            min_area: optional(min_area, "min_area", 0.0)?,
        },
        SelectionParam::Vertices { facing } => {
            Selection::Vertices { facing: facing.as_ref().map(&resolve_facing).transpose()? }
        }
        SelectionParam::Edges { min_angle, along_edge } => Selection::Edges {
            min_angle: optional(min_angle, "min_angle", DEFAULT_EDGE_ANGLE)?,
            along_edge: *along_edge,
        },
    })
}

/// The selection for static checks: constants as they are; an expression
/// stands for a general value (1: a valid count, and a height or latitude
/// off the special 0), since its real values are only known when compiling.
pub fn selection_for_check(selection: &SelectionParam) -> Option<Selection> {
    resolve(selection, |n| Ok(n.as_const().unwrap_or(1.0))).ok()
}
