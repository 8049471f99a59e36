//! Turning a document selection (numbers that may be expressions) into the
//! core's [`Selection`].

use greeble::{Axes, Face, MAX_SELECTION_POINTS, Selection};

use crate::document::SelectionParam;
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
        SelectionParam::Scatter { n } => Selection::Scatter { n: count("n", n)? },
    })
}

/// The selection for static checks: constants as they are; an expression
/// stands for a general value (1: a valid count, and a height or latitude
/// off the special 0), since its real values are only known when compiling.
pub fn selection_for_check(selection: &SelectionParam) -> Option<Selection> {
    resolve(selection, |n| Ok(n.as_const().unwrap_or(1.0))).ok()
}
