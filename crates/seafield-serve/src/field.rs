//! The potential field on a grid, for the page's field layer.

use seafield::field::Field;
use seafield::{Scenario, Vec2};
use serde_json::{Value, json};

use crate::error::ServeError;

/// The potential of `scenario` (the planned one) at the centres of about `cells` square-ish
/// cells over the box `min`–`max`: `{min, max, nx, ny, potential}`, row-major from the
/// south-west corner, `null` where the potential is infinite (inside an obstacle or its
/// safety boundary).
///
/// # Units
/// Nm for the box; the potential in the field's own units.
///
/// # Errors
/// A box that is empty or not finite.
pub(crate) fn sample(
    scenario: &Scenario,
    min: Vec2,
    max: Vec2,
    cells: usize,
) -> Result<Value, ServeError> {
    let (w, h) = (max.x - min.x, max.y - min.y);
    if !(w.is_finite() && h.is_finite() && w > 0.0 && h > 0.0) {
        return Err(ServeError::Invalid {
            message: format!(
                "the box [{}, {}] – [{}, {}] is empty: max must exceed min in x and y",
                min.x, min.y, max.x, max.y
            ),
            field: Some("min".into()),
        });
    }
    let cells = cells.max(1) as f64;
    let nx = ((cells * w / h).sqrt().round() as usize).clamp(1, cells as usize);
    let ny = ((cells / nx as f64).floor() as usize).max(1);
    let field = Field::new(scenario);
    let mut potential = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let p = Vec2::new(
                min.x + (i as f64 + 0.5) * w / nx as f64,
                min.y + (j as f64 + 0.5) * h / ny as f64,
            );
            let u = field.potential(p);
            potential.push(if u.is_finite() { json!(u) } else { Value::Null });
        }
    }
    Ok(json!({
        "min": [min.x, min.y],
        "max": [max.x, max.y],
        "nx": nx,
        "ny": ny,
        "potential": potential,
    }))
}
