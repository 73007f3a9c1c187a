//! `declare_variables!`: a model's variables declared once, with their value references and
//! typed handles.

/// Declares a model's variables once: a value reference per variable (its index) and the
/// `static` table of [`Var`](crate::Var)s that everything else derives from.
///
/// A variable's constant is a `usize` value reference, or with `: Int` / `: Bool` a typed handle
/// ([`Int`](crate::Int), [`Bool`](crate::Bool)) whose `get` reads an `i32` / `bool`.
/// After a `;`, groups name runs of Real variables declared one after the other, read and written
/// as arrays ([`Group`](crate::Group)). Handles and groups are checked against the
/// declaration at compile time.
///
/// ```
/// use fmu_export::{declare_variables, Var};
/// declare_variables! {
///     pub static VARIABLES;
///     K = Var::parameter("k", 1.0, "N/m", "spring constant"),
///     N: Int = Var::int_parameter("n", 10, "sub-steps"),
///     X_1 = Var::state_output("x_1", "m", "position 1"),
///     X_2 = Var::state_output("x_2", "m", "position 2"),
///     DER_X_1 = Var::derivative("der(x_1)", X_1, "m/s", "velocity 1"),
///     DER_X_2 = Var::derivative("der(x_2)", X_2, "m/s", "velocity 2");
///     X = X_1..=X_2,
/// }
/// assert_eq!((K, N.vr(), X.vr(1)), (0, 1, 3));
/// assert_eq!(VARIABLES[DER_X_2].derivative_of, Some(X_2));
/// ```
#[macro_export]
macro_rules! declare_variables {
    ($vis:vis static $table:ident;
     $( $name:ident $(: $kind:ident)? = $decl:expr ),* $(,)?
     $(; $( $group:ident = $first:ident ..= $last:ident ),* $(,)? )?
    ) => {
        #[allow(non_camel_case_types, clippy::upper_case_acronyms, dead_code)]
        #[repr(usize)]
        enum __VarIndex { $($name),* }
        const __DECLARED: &[$crate::Var] = &[ $($decl),* ];
        $vis static $table: &[$crate::Var] = __DECLARED;
        $( $crate::declare_variables!(@handle $vis $name $($kind)?); )*
        $($(
            #[allow(dead_code)]
            $vis const $group: $crate::Group<{ $last - $first + 1 }> =
                $crate::Group::declared(__DECLARED, $first);
        )*)?
    };
    (@handle $vis:vis $name:ident) => {
        #[allow(dead_code)]
        $vis const $name: usize = __VarIndex::$name as usize;
    };
    (@handle $vis:vis $name:ident Int) => {
        #[allow(dead_code)]
        $vis const $name: $crate::Int =
            $crate::Int::declared(__DECLARED, __VarIndex::$name as usize);
    };
    (@handle $vis:vis $name:ident Bool) => {
        #[allow(dead_code)]
        $vis const $name: $crate::Bool =
            $crate::Bool::declared(__DECLARED, __VarIndex::$name as usize);
    };
}
