//! The recordings' layout: time series grouped into plots by quantity family and unit, the panels, and
//! the view properties (camera, legends, axes) that rerun 0.36.3's Rust blueprint API cannot set.

use rerun::blueprint::components::{Corner2D, PanelState};
use rerun::blueprint::{
    Blueprint, BlueprintPanel, ContainerLike, SelectionPanel, TimePanel, TimeSeriesView,
};
use rerun::external::re_log_types::BlueprintActivationCommand;
use rerun::external::re_sdk_types::blueprint::archetypes::{PlotLegend, ScalarAxis};
use rerun::log::{LogMsg, TimeColumn};
use rerun::{
    AsComponents, EntityPath, RecordingStream, RecordingStreamBuilder, RecordingStreamError,
    Scalars, SerializedComponentBatch, SeriesLines,
};

use super::style::{entity, rgb, LEGEND_ROW, PALETTE};

/// Time series grouped into plots, one per quantity family and unit, leaving out those identically zero
/// and drawing a series identical to another of its plot once.
#[derive(Default)]
pub(super) struct Plots {
    pub(super) plots: Vec<Plot>,
    /// Names of the series left out (identically zero).
    pub(super) dropped: Vec<String>,
    /// (series kept, the identical series drawn with it).
    pub(super) merged: Vec<(String, String)>,
}

pub(super) struct Plot {
    pub(super) title: String,
    /// The series, in the order added.
    pub(super) series: Vec<Series>,
}

pub(super) struct Series {
    pub(super) path: EntityPath,
    /// The column name (`a_head_z`).
    pub(super) column: String,
    pub(super) unit: String,
    /// Columns identical to this one (one rigid body's pitch at several sensors).
    pub(super) same: Vec<String>,
    pub(super) values: Vec<f64>,
}

impl Series {
    /// The legend name: `column (unit)`, or `column = other, … (unit)` for identical series.
    fn name(&self) -> String {
        if self.same.is_empty() {
            format!("{} ({})", self.column, self.unit)
        } else {
            format!(
                "{} = {} ({})",
                self.column,
                self.same.join(" = "),
                self.unit
            )
        }
    }
}

impl Plots {
    pub(super) fn add(
        &mut self,
        title: &str,
        path: &[&str],
        column: &str,
        unit: &str,
        values: Vec<f64>,
    ) {
        if values.iter().all(|v| *v == 0.0) {
            self.dropped.push(column.to_string());
            return;
        }
        let k = match self.plots.iter().position(|p| p.title == title) {
            Some(k) => k,
            None => {
                self.plots.push(Plot {
                    title: title.to_string(),
                    series: Vec::new(),
                });
                self.plots.len() - 1
            }
        };
        let plot = &mut self.plots[k];
        if let Some(s) = plot.series.iter_mut().find(|s| s.values == values) {
            s.same.push(column.to_string());
            self.merged.push((s.column.clone(), column.to_string()));
            return;
        }
        plot.series.push(Series {
            path: entity(path),
            column: column.to_string(),
            unit: unit.to_string(),
            same: Vec::new(),
            values,
        });
    }

    /// Logs every series (Scalars, columnar) with a static SeriesLines name and a colour of its own in
    /// its plot.
    pub(super) fn log(
        &self,
        rec: &RecordingStream,
        index: &dyn Fn() -> Vec<TimeColumn>,
    ) -> Result<(), RecordingStreamError> {
        for plot in &self.plots {
            for (i, s) in plot.series.iter().enumerate() {
                let lines = SeriesLines::new()
                    .with_names([s.name()])
                    .with_colors([rgb(PALETTE[i % PALETTE.len()])]);
                rec.log_static(s.path.clone(), &lines)?;
                let columns = Scalars::new(s.values.clone()).columns_of_unit_batches()?;
                rec.send_columns(s.path.clone(), index(), columns)?;
            }
        }
        Ok(())
    }

    /// The `info` lines on the series left out or drawn with an identical one.
    pub(super) fn dropped_note(&self) -> String {
        let mut out = String::new();
        if !self.dropped.is_empty() {
            out.push_str(&format!(
                "Not plotted (identically zero over the recording): {}.\n\n",
                quoted(self.dropped.iter())
            ));
        }
        if !self.merged.is_empty() {
            out.push_str(&format!(
                "Drawn once, with the identical series they equal (sensors on one rigid body share its \
                 pitch): {}.\n\n",
                self.merged
                    .iter()
                    .map(|(kept, same)| format!("`{same}` = `{kept}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        out
    }
}

fn quoted<'a>(names: impl Iterator<Item = &'a String>) -> String {
    names
        .map(|d| format!("`{d}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Plot {
    /// A time-series view of this plot's entities, its legend in the top left corner above the data: the
    /// value axis is given head room for the legend's rows (LEGEND_ROW points each) in a plot about
    /// `height` points high (what the blueprint gives it in a 1600×1000 window).
    pub(super) fn view(&self, props: &mut ViewProperties, height: f64) -> ContainerLike {
        let (lo, hi) = self
            .series
            .iter()
            .flat_map(|s| &s.values)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(*v), hi.max(*v))
            });
        let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
        let room = ((LEGEND_ROW * self.series.len() as f64 + 16.0) / height).min(0.7);
        let bottom = lo - 0.04 * span;
        let top = bottom + (hi + 0.02 * span - bottom) / (1.0 - room);
        let view = TimeSeriesView::new(self.title.clone())
            .with_contents(self.series.iter().map(|s| s.path.to_string()));
        props.view(
            view,
            &[
                (
                    "PlotLegend",
                    &PlotLegend::new().with_corner(Corner2D::LeftTop),
                ),
                ("ScalarAxis", &ScalarAxis::new().with_range([bottom, top])),
            ],
        )
    }
}

/// The time panel on `timeline` and collapsed, like the side panels, to leave the room to the views.
pub(super) fn with_panels(blueprint: Blueprint, timeline: &str) -> Blueprint {
    blueprint
        .with_time_panel(
            TimePanel::new()
                .with_timeline(timeline)
                .with_state(PanelState::Collapsed),
        )
        .with_blueprint_panel(BlueprintPanel::from_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::from_state(PanelState::Collapsed))
}

/// View properties the Rust blueprint API of rerun 0.36.3 has no setter for (the 3-D eye, plot legends,
/// value axes), logged into the blueprint next to the views they belong to (`view/<id>/<Archetype>`, as the
/// Python SDK does).
#[derive(Default)]
pub(super) struct ViewProperties(Vec<(EntityPath, Vec<SerializedComponentBatch>)>);

impl ViewProperties {
    pub(super) fn view(
        &mut self,
        view: impl Into<ContainerLike>,
        properties: &[(&str, &dyn AsComponents)],
    ) -> ContainerLike {
        let view = view.into();
        if let ContainerLike::View(v) = &view {
            for (name, archetype) in properties {
                let path = v
                    .blueprint_path()
                    .join(&EntityPath::from_single_string(*name));
                self.0.push((path, archetype.as_serialized_batches()));
            }
        }
        view
    }
}

/// Why the blueprint's messages could not be built.
#[derive(Debug, thiserror::Error)]
pub(super) enum BlueprintError {
    /// The in-memory stream failed.
    #[error(transparent)]
    Rerun(#[from] RecordingStreamError),
    /// The SDK sent no blueprint store (a change of rerun's internals).
    #[error("the blueprint has no store")]
    NoStore,
}

/// The blueprint's messages with `props` added to its store, ready for `RecordingStream::send_blueprint`.
/// The Rust SDK builds a blueprint's messages only inside `Blueprint::send`, so it is sent to an in-memory
/// stream first and the messages of its blueprint store are taken from there.
pub(super) fn blueprint_messages(
    app_id: &'static str,
    blueprint: &Blueprint,
    props: &ViewProperties,
) -> Result<(Vec<LogMsg>, BlueprintActivationCommand), BlueprintError> {
    let (mem, storage) = RecordingStreamBuilder::new(app_id).enabled(true).memory()?;
    blueprint.send(&mem, Default::default())?;
    let msgs = storage.take();
    let store = msgs
        .iter()
        .find_map(|m| match m {
            LogMsg::SetStoreInfo(info) if info.info.store_id.is_blueprint() => {
                Some(info.info.store_id.clone())
            }
            _ => None,
        })
        .ok_or(BlueprintError::NoStore)?;
    let mut out: Vec<LogMsg> = msgs
        .into_iter()
        .filter(|m| !matches!(m, LogMsg::BlueprintActivationCommand(_)) && m.store_id() == &store)
        .collect();
    let (bp, bp_storage) = RecordingStreamBuilder::new(app_id)
        .recording_id(store.recording_id().clone())
        .blueprint()
        .enabled(true)
        .memory()?;
    bp.set_log_time_enabled(false);
    bp.set_time_sequence("blueprint", 0);
    for (path, batches) in &props.0 {
        bp.log_serialized_batches(path.clone(), false, batches.iter().cloned())?;
    }
    out.extend(bp_storage.take().into_iter().filter_map(|m| match m {
        LogMsg::ArrowMsg(_, arrow) => Some(LogMsg::ArrowMsg(store.clone(), arrow)),
        _ => None,
    }));
    let activation = BlueprintActivationCommand {
        blueprint_id: store,
        make_active: true,
        make_default: true,
    };
    Ok((out, activation))
}
