//! The Accuracy window's plot (FLIP against frame time on a logarithmic
//! axis, the Pareto front in red) and the FLIP map's colour scale.

use eframe::egui;
use egui_plot::{GridInput, GridMark, HoverPosition, Line, Plot, PlotPoint, Points};

use crate::accuracy::ladder::{self, LevelResult};

/// The plot's x coordinate of a time: log10 of milliseconds.
fn log_ms(time_ms: f64) -> f64 {
    time_ms.max(1e-3).log10()
}

/// A time for an axis tick or a label, from its log10(ms) coordinate.
fn ms_label(log: f64) -> String {
    let ms = 10f64.powf(log);
    if ms >= 10.0 {
        format!("{ms:.0} ms")
    } else if ms >= 1.0 {
        format!("{ms:.1} ms")
    } else {
        format!("{ms:.2} ms")
    }
}

/// How many labelled marks the FLIP axis aims for.
const FLIP_MARKS: f64 = 5.0;

/// The FLIP axis's marks: a 1, 2 or 5 × 10ⁿ step giving about
/// [`FLIP_MARKS`] labelled marks over the visible range, with fifths of it
/// between (the default spacer's powers of ten left a narrow range of
/// errors, 0.016 to 0.020, with one label).
fn flip_marks(input: GridInput) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    let span = (hi - lo).abs().max(1e-9);
    let raw = span / FLIP_MARKS;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].into_iter().map(|m| m * magnitude).find(|s| *s >= raw).unwrap_or(raw);
    let fine = step / 5.0;
    let first = (lo / fine).ceil() as i64;
    let last = (hi / fine).floor() as i64;
    (first..=last)
        .map(|k| {
            let value = k as f64 * fine;
            let major = k.rem_euclid(5) == 0;
            GridMark { value, step_size: if major { step } else { fine } }
        })
        .collect()
}

/// The scatter plot (time on a logarithmic axis labelled in ms, FLIP up);
/// hovering a point names its level, FLIP and time. Returns the level the
/// user clicked.
pub(in crate::ui) fn plot(ui: &mut egui::Ui, results: &[LevelResult]) -> Option<usize> {
    let front = ladder::pareto_front(results);
    let point = |r: &LevelResult| [log_ms(r.time_ms), f64::from(r.flip_mean)];
    let mut front_points: Vec<[f64; 2]> =
        results.iter().zip(&front).filter(|(_, on)| **on).map(|(r, _)| point(r)).collect();
    front_points.sort_by(|a, b| a[0].total_cmp(&b[0]));
    let response = Plot::new("accuracy plot")
        .height(170.0)
        .x_axis_label("frame time (logarithmic)")
        .y_axis_label("FLIP mean")
        .x_axis_formatter(|mark, _| ms_label(mark.value))
        .y_grid_spacer(flip_marks)
        .y_axis_formatter(|mark, _| format!("{:.3}", mark.value))
        .label_formatter(|hover| match hover {
            HoverPosition::NearDataPoint { plot_name, position, .. } => {
                Some(format!("{plot_name}\nFLIP {:.4}\n{}", position.y, ms_label(position.x)))
            }
            HoverPosition::Elsewhere { .. } => None,
        })
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .show(ui, |plot_ui| {
            plot_ui.line(Line::new("Pareto front", front_points).color(egui::Color32::RED));
            for (r, on) in results.iter().zip(&front) {
                let color = if *on { egui::Color32::RED } else { egui::Color32::LIGHT_BLUE };
                plot_ui.points(Points::new(r.level.name.clone(), vec![point(r)]).radius(5.0).color(color).filled(true));
            }
        });
    let clicked = response.response.clicked();
    let pos = response.response.interact_pointer_pos()?;
    if !clicked {
        return None;
    }
    let distance = |r: &LevelResult| {
        let [x, y] = point(r);
        response.transform.position_from_point(&PlotPoint::new(x, y)).distance(pos)
    };
    let (k, d) = results.iter().enumerate().map(|(k, r)| (k, distance(r))).min_by(|a, b| a.1.total_cmp(&b.1))?;
    (d < 12.0).then_some(k)
}

/// The FLIP map's colour scale (magma, 0 to 1) as a strip with its ends labelled.
pub(in crate::ui) fn legend(ui: &mut egui::Ui, texture: &mut Option<egui::TextureHandle>) {
    let strip = texture.get_or_insert_with(|| {
        let lut = nv_flip::magma_lut();
        let bytes = lut.to_vec();
        let image = egui::ColorImage::from_rgb([bytes.len() / 3, 1], &bytes);
        ui.ctx().load_texture("flip colour scale", image, egui::TextureOptions::LINEAR)
    });
    ui.horizontal(|ui| {
        ui.label("FLIP 0");
        let image = egui::Image::new(&*strip).fit_to_exact_size(egui::vec2(160.0, 10.0)).maintain_aspect_ratio(false);
        ui.add(image);
        ui.label("1 (clearly visible)");
    });
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_flip_axis_has_several_labelled_marks_over_a_narrow_range() {
        let input = super::GridInput { bounds: (0.0158, 0.0342), base_step_size: 1e-4 };
        let marks = super::flip_marks(input);
        let major: Vec<f64> = marks.iter().filter(|m| m.step_size > 0.004).map(|m| m.value).collect();
        assert!((3..=10).contains(&major.len()), "{major:?}");
        assert!(marks.iter().all(|m| (0.0158..=0.0342).contains(&m.value)));
    }

    #[test]
    fn the_time_axis_is_labelled_in_milliseconds() {
        assert_eq!(super::ms_label(super::log_ms(12.3)), "12 ms");
        assert_eq!(super::ms_label(super::log_ms(2.5)), "2.5 ms");
        assert_eq!(super::ms_label(super::log_ms(0.25)), "0.25 ms");
        assert_eq!(super::ms_label(super::log_ms(0.0)), "0.00 ms");
    }
}
