//! The calling-sequence state machines of FMI 2.0.4 (Model Exchange section 3.2.3, Co-Simulation
//! section 4.2.4): the function enum with the states (the core's, core/state.rs, whose names are
//! FMI 2.0's) each function may be called in, generated from the one table of functions.rs.

pub use crate::core::state::State;
#[cfg(test)]
use crate::core::state::{ALL_STATES, LIVE_STATES};

/// A set of states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Mask(u16);

impl Mask {
    const fn of(states: &[State]) -> Mask {
        let mut bits = 0;
        let mut i = 0;
        while i < states.len() {
            bits |= states[i].bit();
            i += 1;
        }
        Mask(bits)
    }
    #[inline]
    pub const fn contains(self, s: State) -> bool {
        self.0 & s.bit() != 0
    }
}

use State::*;

/// The interface a function belongs to (ME functions are illegal in a CS instance and vice
/// versa).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    Both,
    ModelExchange,
    CoSimulation,
}

/// Generates [`Func`] and its queries from the rows of `fmi2_function_table!` (functions.rs).
macro_rules! function_enum {
    ({} $(
        $variant:ident = $cname:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty,
        $interface:ident, [$($state:ident),* $(,)?] => $body:ident;
    )*) => {
        /// The FMI 2.0 functions.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum Func {
            $($variant,)*
        }

        /// Every function, in the order of the table.
        pub const ALL_FUNCS: [Func; [$(stringify!($variant)),*].len()] = [$(Func::$variant),*];

        impl Func {
            /// The C symbol name, e.g. "fmi2DoStep".
            pub const fn name(self) -> &'static str {
                match self {
                    $(Func::$variant => stringify!($cname),)*
                }
            }

            /// The interface the function belongs to.
            pub const fn interface(self) -> Interface {
                match self {
                    $(Func::$variant => Interface::$interface,)*
                }
            }

            /// The states this function may be called in.
            pub const fn allowed(self) -> Mask {
                match self {
                    $(Func::$variant => Mask::of(&[$($state),*]),)*
                }
            }
        }
    };
}

crate::fmi2_function_table!(function_enum, {});

impl Func {
    /// Whether the function belongs to the given interface.
    pub const fn applies_to(self, co_simulation: bool) -> bool {
        match self.interface() {
            Interface::Both => true,
            Interface::ModelExchange => !co_simulation,
            Interface::CoSimulation => co_simulation,
        }
    }

    /// The states an instance of that interface may call the function in: [`Func::allowed`]
    /// if the function is of its interface, none otherwise. One table lookup, as every call
    /// asks it.
    #[inline]
    pub fn allowed_for(self, co_simulation: bool) -> Mask {
        const fn table(co_simulation: bool) -> [Mask; ALL_FUNCS.len()] {
            let mut out = [Mask(0); ALL_FUNCS.len()];
            let mut i = 0;
            while i < ALL_FUNCS.len() {
                let f = ALL_FUNCS[i];
                if f.applies_to(co_simulation) {
                    out[f as usize] = f.allowed();
                }
                i += 1;
            }
            out
        }
        const CS: [Mask; ALL_FUNCS.len()] = table(true);
        const ME: [Mask; ALL_FUNCS.len()] = table(false);
        if co_simulation {
            CS[self as usize]
        } else {
            ME[self as usize]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_call_table_is_interface_and_states() {
        for f in ALL_FUNCS {
            for cs in [false, true] {
                for s in ALL_STATES {
                    assert_eq!(
                        f.allowed_for(cs).contains(s),
                        f.applies_to(cs) && f.allowed().contains(s),
                        "{} cs={cs} {}",
                        f.name(),
                        s.name()
                    );
                }
            }
        }
    }

    #[test]
    fn names_are_unique_and_prefixed() {
        let mut names: Vec<_> = ALL_FUNCS.iter().map(|f| f.name()).collect();
        assert!(names.iter().all(|n| n.starts_with("fmi2")));
        names.sort();
        names.dedup();
        assert_eq!(names.len(), 44);
        assert_eq!(ALL_FUNCS.len(), 44);
    }

    #[test]
    fn do_step_only_in_step_complete() {
        for s in LIVE_STATES.iter().chain([&Error, &Fatal, &StartAndEnd]) {
            assert_eq!(
                Func::DoStep.allowed().contains(*s),
                *s == StepComplete,
                "{s:?}"
            );
        }
    }

    #[test]
    fn nothing_but_free_and_version_queries_in_fatal() {
        for f in ALL_FUNCS {
            let ok = matches!(
                f,
                Func::FreeInstance | Func::GetTypesPlatform | Func::GetVersion
            );
            assert_eq!(f.allowed().contains(Fatal), ok, "{f:?}");
        }
    }
}
