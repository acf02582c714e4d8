//! The `orbit` study's file and figure, and the panel of a disk-centre path in the
//! bearing that `fig4` and `fig5` draw too.

use anyhow::Result;
use model::EventKind;
use model::state::{DPHI, U, V};
use plot::{Color, Figure, LegendPosition, Line, Panel, Scatter, palette};
use rotor::orbits::Trajectory;
use rotor::signature::{self, SignatureSettings};
use store::FileWriter;

/// The unit of a state row.
const STATE_UNIT: &str = "eps, eps omega, rad, omega";

/// Writes the trajectory's events (`/events/*`), final state, samples (when asked for),
/// the integrator's work and the orbit signature of the run's second half
/// ([`rotor::signature::of_second_half`], the pins of `p`): root attributes `signature`,
/// `signature_period`, `force_levels`, `signature_label`.
pub fn write(w: &mut FileWriter, p: &model::Params, tr: &Trajectory, samples: bool) -> Result<()> {
    let (ev, names) = (&tr.events, &tr.state_names);
    let (n, dim) = (ev.len(), tr.final_state.len());
    w.put("/events/time", &ev.time, &[n], "1/omega", "event time tau")?;
    w.write_i64("/events/kind", &ev.kind, &[n])?;
    w.set_attr("/events/kind", "kinds", EventKind::mapping())?;
    let mapping = EventKind::mapping();
    w.set_attr("/events/kind", store::schema::ENUM_MAPPING_ATTR, mapping)?;
    let doc = "event kind code, mapping in `kinds`";
    w.set_attr("/events/kind", "description", doc)?;
    w.write_i64("/events/contact", &ev.contact, &[n])?;
    let doc = "contact: pins 0..n_pins-1, ring -1";
    w.set_attr("/events/contact", "description", doc)?;
    let doc = "state at the event, columns as named in `columns`";
    w.put("/events/state", &ev.state, &[n, dim], STATE_UNIT, doc)?;
    crate::output::set_state_columns(w, "/events/state", names)?;
    let doc = "normal force at the event; at a force peak, the peak force";
    w.put(
        "/events/normal_force",
        &ev.normal_force,
        &[n],
        "k1 eps",
        doc,
    )?;
    let doc = "state at the end time";
    w.put("/final_state", &tr.final_state, &[dim], STATE_UNIT, doc)?;
    crate::output::set_state_columns(w, "/final_state", names)?;
    w.set_attr("/", "t_end", tr.t_final)?;
    if samples {
        let rows: Vec<f64> = tr
            .samples
            .iter()
            .flat_map(|(t, x)| std::iter::once(*t).chain(x.iter().copied()))
            .collect();
        crate::output::write_samples(w, "/samples", &rows, names)?;
    }
    let s = &tr.stats;
    w.set_attr("/", "rhs_evals", s.rhs_evals as i64)?;
    w.set_attr("/", "event_evals", s.event_evals as i64)?;
    w.set_attr("/", "accepted_steps", s.accepted_steps as i64)?;
    w.set_attr("/", "rejected_steps", s.rejected_steps as i64)?;
    let sig = signature::of_second_half(tr, p, &SignatureSettings::default());
    w.set_attr("/", "signature", sig.kind.name())?;
    w.set_attr("/", "signature_period", i64::from(sig.period_revolutions))?;
    w.set_attr("/", "force_levels", sig.force_levels as i64)?;
    w.set_attr("/", "signature_label", sig.label())?;
    Ok(())
}

/// A panel of the disk centre's `path` in the bearing (`outline`, grey) in `color`, with
/// the contact `onsets` marked (none: no marks).
pub fn bearing_panel(
    outline: &[Vec<(f64, f64)>],
    path: Vec<(f64, f64)>,
    color: Color,
    onsets: &[(f64, f64)],
) -> Panel {
    let mut panel = Panel::new().x_label("u = x/eps").y_label("v = y/eps");
    for c in outline {
        panel = panel.line(Line::new(c.clone()).color(palette(7)).width(1));
    }
    panel = panel.line(Line::new(path).color(color).width(1));
    if !onsets.is_empty() {
        let marks = Scatter::new(onsets.to_vec()).color(palette(3)).size(4.0);
        panel = panel.scatter(marks.label("onsets"));
    }
    panel
}

/// The lateral displacement `|B|` against time (`radius`, in `color`).
pub fn radius_panel(radius: Vec<(f64, f64)>, color: Color) -> Panel {
    let line = Line::new(radius).color(color).width(1);
    Panel::new().x_label("tau").y_label("|B| (eps)").line(line)
}

/// The rotor speed `phi'` against time (`speed`, in `color`) up to `t_end`, over the
/// critical speed `phi' = 1`.
pub fn speed_panel(speed: Vec<(f64, f64)>, t_end: f64, color: Color) -> Panel {
    let critical = Line::new(vec![(0.0, 1.0), (t_end, 1.0)]).color(palette(7));
    Panel::new()
        .x_label("tau")
        .y_label("phi' (omega)")
        .line(critical.width(1).label("critical speed"))
        .line(Line::new(speed).color(color).width(2))
        .legend(LegendPosition::BottomRight)
}

/// The path of the disk centre in the bearing with the contact onsets, and `|B|` and
/// `phi'` against time.
pub fn draw(p: &model::Params, tr: &Trajectory) -> Figure {
    let (samples, ev) = (&tr.samples, &tr.events);
    let onsets: Vec<(f64, f64)> = ev
        .kind
        .iter()
        .zip(ev.state.chunks(ev.dim.max(1)))
        .filter(|&(&k, _)| k == EventKind::Onset.code())
        .map(|(_, x)| (x[U], x[V]))
        .collect();
    let xy = samples.iter().map(|(_, x)| (x[U], x[V])).collect();
    let outline = rotor::regime::bearing_outline(p);
    let path = bearing_panel(&outline, xy, palette(0), &onsets).title("disk centre");
    let series = |f: &dyn Fn(&[f64]) -> f64| -> Vec<(f64, f64)> {
        samples.iter().map(|(t, x)| (*t, f(x))).collect()
    };
    let t_end = samples.last().map_or(1.0, |(t, _)| *t);
    let radius = radius_panel(series(&|x| x[U].hypot(x[V])), palette(0));
    let radius = radius.title("lateral displacement");
    let speed = speed_panel(series(&|x| x[DPHI]), t_end, palette(1)).title("rotor speed");
    Figure::new(1800, 600)
        .grid(1, 3)
        .panel(path)
        .panel(radius)
        .panel(speed)
}
