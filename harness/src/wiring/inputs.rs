//! Where a port's input values come from, and whether the FMU already holds them.
//!
//! A port whose inputs are all unconnected gives its FMU the same values until what they are
//! worked out from changes (its base values, a scenario's modifiers, a connection): then they
//! are neither worked out nor given again (a scenario's override of an unconnected input goes
//! once, not at every step). The rule that keeps that cache true — whatever changes the
//! sources, the base values or the modifiers drops `held` — is this type's: they can be
//! changed only through [`Inputs::change`], which drops it.

/// A port's input values' sources (`None`: unconnected, kept at its base value), base values
/// and modifiers, one of each per value.
#[derive(Debug)]
pub struct Inputs<T, S, M> {
    sources: Vec<Option<S>>,
    base: Vec<T>,
    mods: Vec<M>,
    /// No input is connected and the FMU holds the values as the port last gave them.
    held: bool,
}

/// What the input values are worked out from, open to change ([`Inputs::change`]).
pub struct Change<'a, T, S, M> {
    pub sources: &'a mut Vec<Option<S>>,
    pub base: &'a mut Vec<T>,
    pub mods: &'a mut Vec<M>,
}

impl<T, S, M> Default for Inputs<T, S, M> {
    fn default() -> Self {
        Inputs { sources: Vec::new(), base: Vec::new(), mods: Vec::new(), held: false }
    }
}

impl<T, S, M> Inputs<T, S, M> {
    /// The sources, base values and modifiers to change: the FMU then no longer holds what
    /// they give.
    pub fn change(&mut self) -> Change<'_, T, S, M> {
        self.held = false;
        Change { sources: &mut self.sources, base: &mut self.base, mods: &mut self.mods }
    }

    pub fn sources(&self) -> &[Option<S>] {
        &self.sources
    }

    pub fn base(&self) -> &[T] {
        &self.base
    }

    pub fn mods(&self) -> &[M] {
        &self.mods
    }

    /// How many input values (array elements counted).
    pub fn count(&self) -> usize {
        self.sources.len()
    }

    /// The FMU holds the values as the port last gave them: nothing to give.
    pub fn held(&self) -> bool {
        self.held
    }

    /// The values were just given: held from now on if none is connected.
    pub fn given(&mut self) {
        self.held = self.sources.iter().all(Option::is_none);
    }

    /// The FMU's inputs may have moved under the port (its state set, a reset): give them again.
    pub fn forget(&mut self) {
        self.held = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn held_only_while_nothing_is_connected_and_nothing_changed() {
        let mut inputs: Inputs<f64, usize, f64> = Inputs::default();
        let c = inputs.change();
        c.sources.extend([None, None]);
        c.base.extend([1.0, 2.0]);
        c.mods.extend([0.0, 0.0]);
        inputs.given();
        assert!(inputs.held());
        inputs.change().base[1] = 3.0;
        assert!(!inputs.held(), "a change drops it");
        inputs.given();
        inputs.forget();
        assert!(!inputs.held());
        inputs.change().sources[0] = Some(7);
        inputs.given();
        assert!(!inputs.held(), "a connected input is worked out at every step");
    }
}
