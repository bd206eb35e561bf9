"""Camera rigs as hard constraints of the ``qp`` solver: a dolly on a rail
(:mod:`shotkit.rigs.dolly`), a crane (:mod:`shotkit.rigs.crane`)."""
