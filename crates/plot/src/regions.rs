//! Marked regions of a panel and their enlargements: a rectangle in data units labelled
//! (a), (b), …, and a panel showing just that rectangle.

use crate::color::Color;
use crate::error::{PlotError, Result};
use crate::panel::{Axis, Layer, LegendPosition, Panel, PointColors, Range, Scatter};

/// A rectangle marking a region of a panel (e.g. the part shown enlarged elsewhere).
#[derive(Debug, Clone, PartialEq)]
pub struct Region {
    /// `(x_min, x_max)` in data units.
    pub x: (f64, f64),
    /// `(y_min, y_max)` in data units.
    pub y: (f64, f64),
    /// Label written beside the rectangle, e.g. `"(a)"`.
    pub label: String,
    /// Rectangle and label colour.
    pub color: Color,
}

impl Panel {
    /// Marks a region with a rectangle and a label. With an empty label the region is
    /// labelled `(a)`, `(b)`, `(c)`, … by its position in the list.
    pub fn mark_region(mut self, x: (f64, f64), y: (f64, f64), label: &str) -> Self {
        let label = if label.is_empty() {
            region_letter(self.regions.len())
        } else {
            label.to_string()
        };
        self.regions.push(Region {
            x: order(x),
            y: order(y),
            label,
            color: Color::RED,
        });
        self
    }

    /// A new panel showing marked region `index` of this one: same layers (scatter
    /// points outside the region dropped), fixed ranges equal to the region, axis
    /// labels kept and the region's label as title.
    pub fn enlargement(&self, index: usize) -> Result<Panel> {
        let r = self.regions.get(index).ok_or(PlotError::NoSuchRegion {
            index,
            count: self.regions.len(),
        })?;
        let inside = |&(x, y): &(f64, f64)| x >= r.x.0 && x <= r.x.1 && y >= r.y.0 && y <= r.y.1;
        let layers = self
            .layers
            .iter()
            .map(|l| match l {
                Layer::Line(l) => Layer::Line(l.clone()),
                Layer::Scatter(s) => {
                    let keep: Vec<bool> = s.points.iter().map(inside).collect();
                    let points = filter(&s.points, &keep);
                    let colors = match &s.colors {
                        PointColors::Single(c) => PointColors::Single(*c),
                        PointColors::PerPoint(c) if c.len() == s.points.len() => {
                            PointColors::PerPoint(filter(c, &keep))
                        }
                        PointColors::Categories { index, labels }
                            if index.len() == s.points.len() =>
                        {
                            PointColors::Categories {
                                index: filter(index, &keep),
                                labels: labels.clone(),
                            }
                        }
                        // Wrong lengths are reported when the original panel renders;
                        // here keep them wrong so the enlargement reports them too.
                        other => other.clone(),
                    };
                    Layer::Scatter(Scatter {
                        points,
                        colors,
                        size: s.size,
                        label: s.label.clone(),
                    })
                }
            })
            .collect();
        Ok(Panel {
            title: r.label.clone(),
            x: Axis {
                label: self.x.label.clone(),
                range: Range::Fixed(r.x.0, r.x.1),
                scale: self.x.scale,
            },
            y: Axis {
                label: self.y.label.clone(),
                range: Range::Fixed(r.y.0, r.y.1),
                scale: self.y.scale,
            },
            layers,
            regions: Vec::new(),
            legend: LegendPosition::Hidden,
        })
    }
}

/// `(a)`, `(b)`, … for 0, 1, …; past `(z)` it continues `(aa)`, `(ab)`, ….
pub fn region_letter(i: usize) -> String {
    let mut s = String::new();
    let mut n = i;
    loop {
        s.insert(0, char::from(b'a' + (n % 26) as u8));
        if n < 26 {
            break;
        }
        n = n / 26 - 1;
    }
    format!("({s})")
}

fn order((a, b): (f64, f64)) -> (f64, f64) {
    if a <= b { (a, b) } else { (b, a) }
}

fn filter<T: Clone>(v: &[T], keep: &[bool]) -> Vec<T> {
    v.iter()
        .zip(keep)
        .filter(|(_, k)| **k)
        .map(|(x, _)| x.clone())
        .collect()
}
