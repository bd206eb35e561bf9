"""``expect: converged``: the task converged (true) or must not (false)."""

from __future__ import annotations

from typing import Any

from shotkit.check.checks.common import CheckResult
from shotkit.compile.plan import Plan
from shotkit.shotfile.common import Loc
from shotkit.trajectory import Trajectory


def evaluate(
    spec: bool, plan: Plan, traj: Trajectory, summary: dict[str, Any], loc: Loc
) -> list[CheckResult]:
    """Whether the run converged (``traj.converged``) as ``spec`` says.

    Parameters
    ----------
    spec : bool
        True: the run must converge; False: it must not.
    plan : Plan
    traj : Trajectory
        The measured run.
    summary : dict
        The run's ``summary.json``.
    loc : tuple
        The key's location, ``("expect", "converged")``.

    Returns
    -------
    list of CheckResult
        One: ``converged``, its figure 1.0 or 0.0.
    """
    ok = bool(traj.converged) == spec
    word = "converged" if traj.converged else "did not converge"
    return [
        CheckResult(
            "converged",
            float(traj.converged),
            str(spec).lower(),
            ok,
            word + ("" if ok else f" (expected {'to' if spec else 'not to'} converge)"),
            loc,
        )
    ]
