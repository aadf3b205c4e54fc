//! A small f64 triangle rasterizer: near-plane clipping, perspective-correct
//! interpolation of the surface parameter, and a depth test, per sample.

use glam::{DVec2, DVec4};

/// A triangle corner in clip space with the surface parameter it carries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClipVertex {
    /// Clip-space position (wgpu conventions: y up, depth 0..1, w > 0 in front).
    pub clip: DVec4,
    /// The surface parameter `(i/N, j/M)` of this corner.
    pub uv: DVec2,
}

/// The nearest surface seen by one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleHit {
    /// Interpolated 1/w: larger is nearer.
    pub inv_w: f64,
    /// Perspective-correct surface parameter.
    pub uv: DVec2,
    /// Which triangle of the list (its position in `triangles` / 3).
    pub triangle: u32,
}

/// Rasterizes `triangles` into a `width × height` grid of samples placed at
/// `(x + ½, y + ½)`, keeping the nearest hit per sample. Triangles are
/// clipped to the near plane, which for the reversed infinite projection is
/// `w = near` (view-space distance).
pub fn rasterize(
    vertices: &[ClipVertex],
    triangles: &[u32],
    width: u32,
    height: u32,
    near: f64,
) -> Vec<Option<SampleHit>> {
    let mut hits = vec![None; width as usize * height as usize];
    for (triangle, tri) in triangles.chunks_exact(3).enumerate() {
        let corners = [0, 1, 2].map(|k| vertices[tri[k] as usize]);
        let polygon = clip_near(&corners, near);
        for k in 1..polygon.len().saturating_sub(1) {
            draw([polygon[0], polygon[k], polygon[k + 1]], triangle as u32, (width, height), &mut hits);
        }
    }
    hits
}

/// Sutherland–Hodgman against the plane w = w_min.
fn clip_near(tri: &[ClipVertex; 3], w_min: f64) -> Vec<ClipVertex> {
    if tri.iter().all(|v| v.clip.w >= w_min) {
        return tri.to_vec();
    }
    let mut out = Vec::with_capacity(4);
    for k in 0..3 {
        let (a, b) = (tri[k], tri[(k + 1) % 3]);
        let (da, db) = (a.clip.w - w_min, b.clip.w - w_min);
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            let s = da / (da - db);
            out.push(ClipVertex { clip: a.clip.lerp(b.clip, s), uv: a.uv.lerp(b.uv, s) });
        }
    }
    out
}

/// A corner projected to the sample grid.
#[derive(Clone, Copy)]
struct ScreenVertex {
    x: f64,
    y: f64,
    inv_w: f64,
    uv_over_w: DVec2,
}

fn project(v: &ClipVertex, width: u32, height: u32) -> ScreenVertex {
    let inv_w = 1.0 / v.clip.w;
    ScreenVertex {
        x: (v.clip.x * inv_w * 0.5 + 0.5) * f64::from(width),
        y: (0.5 - v.clip.y * inv_w * 0.5) * f64::from(height),
        inv_w,
        uv_over_w: v.uv * inv_w,
    }
}

fn edge(a: &ScreenVertex, b: &ScreenVertex, x: f64, y: f64) -> f64 {
    (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x)
}

fn draw(tri: [ClipVertex; 3], triangle: u32, (width, height): (u32, u32), hits: &mut [Option<SampleHit>]) {
    let [a, b, c] = tri.map(|v| project(&v, width, height));
    let area = edge(&a, &b, c.x, c.y);
    if area == 0.0 || !area.is_finite() {
        return;
    }
    let x0 = a.x.min(b.x).min(c.x).floor().max(0.0) as u32;
    let y0 = a.y.min(b.y).min(c.y).floor().max(0.0) as u32;
    let x1 = (a.x.max(b.x).max(c.x).ceil().min(f64::from(width))) as u32;
    let y1 = (a.y.max(b.y).max(c.y).ceil().min(f64::from(height))) as u32;
    for y in y0..y1 {
        for x in x0..x1 {
            let (px, py) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
            let la = edge(&b, &c, px, py) / area;
            let lb = edge(&c, &a, px, py) / area;
            let lc = 1.0 - la - lb;
            if la < 0.0 || lb < 0.0 || lc < 0.0 {
                continue;
            }
            let inv_w = la * a.inv_w + lb * b.inv_w + lc * c.inv_w;
            let slot = &mut hits[y as usize * width as usize + x as usize];
            if slot.is_some_and(|h| h.inv_w >= inv_w) {
                continue;
            }
            let uv = (a.uv_over_w * la + b.uv_over_w * lb + c.uv_over_w * lc) / inv_w;
            *slot = Some(SampleHit { inv_w, uv, triangle });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, w: f64, u: f64) -> ClipVertex {
        ClipVertex { clip: DVec4::new(x * w, y * w, 0.0, w), uv: DVec2::new(u, 0.0) }
    }

    #[test]
    fn covers_inside_and_interpolates_perspective_correctly() {
        // A triangle over the left half; corner depths 1 and 3.
        let verts = [v(-1.0, -1.0, 1.0, 0.0), v(1.0, -1.0, 3.0, 1.0), v(-1.0, 1.0, 1.0, 0.0)];
        let hits = rasterize(&verts, &[0, 1, 2], 4, 4, 0.01);
        let bottom_left = hits[3 * 4].expect("covered");
        assert_eq!(bottom_left.uv.x, bottom_left.uv.x.clamp(0.0, 1.0));
        assert!(hits[0].is_some() && hits[3].is_none());
        // Along the bottom edge at NDC x = 0.5 (s = 3/4 of the way), linear
        // interpolation gives u = 0.75; perspective-correct gives
        // (s/3) / ((1 - s) + s/3) = 0.5.
        let mid = rasterize(&verts, &[0, 1, 2], 2, 1000, 0.01)[999 * 2 + 1].expect("covered");
        assert!((mid.uv.x - 0.5).abs() < 0.01, "{}", mid.uv.x);
    }

    #[test]
    fn triangle_behind_the_eye_is_clipped_away() {
        let verts = [v(-1.0, -1.0, -1.0, 0.0), v(1.0, -1.0, -1.0, 0.0), v(0.0, 1.0, -1.0, 0.0)];
        assert!(rasterize(&verts, &[0, 1, 2], 8, 8, 0.01).iter().all(Option::is_none));
    }
}
