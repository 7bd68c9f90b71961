//! Overlays drawn over the shaded image: the wireframe (mixed into each covered sample by its
//! distance to the nearest edge, while the triangle loop shades it) and the lights' markers.

use glam::Vec3;

use crate::camera::ndc_to_pixel;
use crate::clip::{outcodes, NOT_FINITE};
use crate::framebuffer::{Rect, SrgbTables};
use crate::limits::MAX_LIGHTS;
use crate::raster::Target;

use super::vertex::FrameConstants;
use super::{RenderSettings, MARKER_SURFACE};

/// Wireframe line colour (sRGB) and half-width in output pixels.
const WIRE_COLOUR: [u8; 4] = [238, 236, 225, 255];
pub(super) const WIRE_HALF_WIDTH_PX: f32 = 0.5;

/// Radius of a light's marker disc, output pixels.
const LIGHT_MARKER_RADIUS_PX: f32 = 4.0;

/// Mixes the wireframe colour over `c` by how much of a line of half-width `half` covers a
/// sample `distance` from the nearest edge.
#[inline]
pub(super) fn wire_over(c: [u8; 4], distance: f32, half: f32) -> [u8; 4] {
    let coverage = (half + 0.5 - distance).clamp(0.0, 1.0);
    if coverage == 0.0 {
        return c;
    }
    let mut out = c;
    for k in 0..3 {
        out[k] = (c[k] as f32 + (WIRE_COLOUR[k] as f32 - c[k] as f32) * coverage + 0.5) as u8;
    }
    out
}

/// Discs at the lights' positions in their colours (brightened to full scale so dim lights stay
/// visible), depth-tested against the scene.
pub(super) fn draw_light_markers(
    target: &mut Target,
    frame: &FrameConstants,
    settings: &RenderSettings,
    tables: &SrgbTables,
    factor: u32,
) {
    let radius = LIGHT_MARKER_RADIUS_PX * factor as f32;
    for light in settings.lights.iter().take(MAX_LIGHTS) {
        let clip = frame.view_proj * light.position.extend(1.0);
        // Behind the near plane, beyond the far one, or not a position at all.
        if outcodes(clip) & (0b11 | NOT_FINITE) != 0 {
            continue;
        }
        let (inv_w, w, h) = (1.0 / clip.w, target.width as i32, target.height as i32);
        // In the whole image's sample rows; a band's own row is `frame.first_row` less.
        let (cx, cy) = ndc_to_pixel(clip.x * inv_w, clip.y * inv_w, frame.width, frame.height);
        let band = frame.first_row as i32;
        let z = clip.z * inv_w;
        let peak = light.colour.max_element();
        let fill = tables.encode_opaque(if peak > 0.0 {
            light.colour / peak
        } else {
            Vec3::ONE
        });
        let rim = [fill[0] / 3, fill[1] / 3, fill[2] / 3, 255];
        let (x0, x1) = (
            ((cx - radius).floor() as i32).max(0),
            ((cx + radius).ceil() as i32).min(w - 1),
        );
        let (y0, y1) = (
            ((cy - radius).floor() as i32 - band).max(0),
            ((cy + radius).ceil() as i32 - band).min(h - 1),
        );
        if x0 <= x1 && y0 <= y1 {
            target.reach_rows(y0, y1);
            target.mark(Rect { x0, y0, x1, y1 });
        }
        for y in y0..=y1 {
            for x in x0..=x1 {
                let (dx, dy) = (x as f32 + 0.5 - cx, (y + band) as f32 + 0.5 - cy);
                let r = (dx * dx + dy * dy).sqrt();
                let Some(i) = target.sample_index(x as u32, y as u32) else {
                    continue;
                };
                if r > radius || z > target.depth[i] {
                    continue;
                }
                target.depth[i] = z;
                target.surfaces[i] = MARKER_SURFACE;
                let c = if r > radius - factor as f32 {
                    rim
                } else {
                    fill
                };
                target.color[i * 4..i * 4 + 4].copy_from_slice(&c);
            }
        }
    }
}
