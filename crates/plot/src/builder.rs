//! Builder methods that set one field and return the value, shared by the panel,
//! series and figure types.

/// `setter!(/// doc, name: Type => field)` (or `=> field.subfield`) defines `pub fn name(mut self, v: Type) -> Self`
/// that stores `v` in `field`; `setter!(/// doc, label)` defines the usual
/// `label(text)` that stores `Some(text.into())` in `label`.
macro_rules! setter {
    ($(#[$doc:meta])* label) => {
        $(#[$doc])*
        pub fn label(mut self, text: impl Into<String>) -> Self {
            self.label = Some(text.into());
            self
        }
    };
    ($(#[$doc:meta])* $name:ident: $ty:ty => $($field:ident).+) => {
        $(#[$doc])*
        pub fn $name(mut self, v: $ty) -> Self {
            self.$($field).+ = v;
            self
        }
    };
}

/// Pairs `x[i]` with `y[i]`; the shorter slice decides the length.
pub(crate) fn zip_xy(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    x.iter().copied().zip(y.iter().copied()).collect()
}
