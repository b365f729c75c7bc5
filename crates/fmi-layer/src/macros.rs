//! [`variable_table!`](crate::variable_table): one declaration per variable, from which the
//! value-reference enum and the static table follow.

/// Declares a model's variables once: expands to `pub enum Var` (each variant's discriminant is
/// its value reference, with `Var::from_vr`) and `pub static VARIABLES: &[Variable]`, in
/// declaration order.
///
/// ```ignore
/// fmi_layer::variable_table! {
///     Q1 = 1, "Q1", Kind::Real { .. }, Input, Continuous, None, "Rotor torque", [];
///     M = 13, "M", Kind::Real { .. }, Output, Continuous, Some(Initial::Calculated), "Torque", [Q1];
/// }
/// ```
/// Each row: variant = value reference, name, [`Kind`](crate::table::Kind), causality,
/// variability (variant names of [`Causality`](crate::table::Causality) and
/// [`Variability`](crate::table::Variability)), `Option<Initial>`, description, and the
/// variants of the inputs it depends on directly.
#[macro_export]
macro_rules! variable_table {
    ($( $var:ident = $vr:literal, $name:literal, $kind:expr, $caus:ident, $varia:ident, $init:expr,
        $desc:literal, [$($dep:ident),*] ; )*) => {
        /// Every variable of the FMU, by name; the discriminant is the value reference.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        #[repr(u32)]
        #[allow(non_camel_case_types)]
        pub enum Var { $(
            #[doc = $desc]
            $var = $vr,
        )* }

        impl Var {
            /// The variable with value reference `vr`.
            pub fn from_vr(vr: u32) -> Option<Var> {
                match vr { $( $vr => Some(Var::$var), )* _ => None }
            }
        }

        /// The table, in the order of `<ModelVariables>`.
        pub static VARIABLES: &[$crate::table::Variable] = &[ $( $crate::table::Variable {
            name: $name,
            value_reference: $vr,
            kind: $kind,
            causality: $crate::table::Causality::$caus,
            variability: $crate::table::Variability::$varia,
            initial: $init,
            description: $desc,
            depends_on: &[$(Var::$dep as u32),*],
        }, )* ];
    };
}
