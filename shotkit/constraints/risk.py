"""Predictive occlusion avoidance (Marchand & Courty 2000, section 3.2): react in time.

:class:`~shotkit.constraints.sweep.OcclusionRisk` predicts when each object will cross a
line of sight; its occlusion-avoidance amplitude rises smoothly as that time approaches::

    alpha_i = alpha_max * smoothstep(1 - t_occ,i / H),     smoothstep(x) = 3x^2 - 2x^3

``alpha_max`` at ``t_occ = 0``, 0 for ``t_occ >= H`` (or none), C^1 in ``t_occ``; each
object gets its own amplitude, a gain schedule that is not differentiated (as in the
paper). With a ``release`` time the amplitude may fall no faster than ``alpha_max``
per ``release`` seconds once the prediction clears, so the camera's own avoiding motion
(which clears the prediction) does not switch the avoidance off and on every step.
See ``docs/risk.md``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from shotkit.constraints.occlusion import OcclusionAvoidance, occlusion_options, refs_of
from shotkit.constraints.sweep import (
    OcclusionRisk,
    RiskReport,
    segment_distances,
    smoothstep_amplitude,
)
from shotkit.geometry.types import Array, Pose
from shotkit.scene.world import World
from shotkit.shotfile.constraints import PredictOcclusionsSpec
from shotkit.tasks.qp import Inequalities
from shotkit.tasks.secondary import CostEval, StepContext

__all__ = [
    "DEFAULT_PREDICTION",
    "OcclusionRisk",
    "PredictOcclusionsSpec",
    "Prediction",
    "PredictiveOcclusionAvoidance",
    "RiskReport",
    "build",
    "segment_distances",
    "smoothstep_amplitude",
]


@dataclass(frozen=True)
class Prediction:
    """How far and how finely the predictive cost sweeps the lines of sight.

    Attributes
    ----------
    horizon : float
        Prediction horizon ``H`` (s).
    samples : int
        Sample intervals over the horizon.
    camera_radius : float
        Camera body radius (m) for the collision prediction (reported only).
    """

    horizon: float = 2.0
    samples: int = 40
    camera_radius: float = 0.1


#: The default sweep of :class:`PredictiveOcclusionAvoidance`.
DEFAULT_PREDICTION = Prediction()


class PredictiveOcclusionAvoidance:
    """Occlusion avoidance whose per-object amplitude follows the predicted risk.

    At each step :class:`OcclusionRisk` predicts when each object will cross a line of
    sight; its amplitude ``alpha_i = alpha * smoothstep(1 - t_occ,i / horizon)`` weighs
    its term in :class:`~shotkit.constraints.occlusion.OcclusionAvoidance` (the gradient
    treats the amplitudes as constants).

    The camera velocity comes from ``ctx.v_prev`` (the twist applied over the previous
    step, camera frame) when the step context has it; without it the camera is assumed
    at rest for the prediction (moving objects and targets are still predicted).

    Parameters
    ----------
    world : World
    targets : sequence of str
    occluders : sequence of str, optional
        Default: every visible object except the targets' objects, ``exclude`` and the
        ground.
    prediction : Prediction
        The sweep's horizon, samples and camera radius.
    release : float
        Time (s) over which an amplitude may fall from ``alpha_max`` to 0 once its
        prediction clears (linear release, the amplitudes of the previous step are the
        cost's ``state``); 0: the paper's law, the amplitude follows the prediction at
        once.
    name : str
    **occlusion
        ``exclude``, ``bell``, ``gate``, ``damper``: as in
        :class:`~shotkit.constraints.occlusion.OcclusionAvoidance` (same defaults); the
        bell's ``alpha`` is ``alpha_max``, the amplitude at ``t_occ = 0``.

    Notes
    -----
    Metrics: those of the occlusion cost, plus ``time_to_occlusion`` and
    ``time_to_collision`` (s, the smallest over the objects, ``horizon`` when nothing is
    predicted) and ``occlusion_alpha`` (the largest amplitude this step).
    """

    def __init__(
        self,
        world: World,
        targets: Sequence[str],
        occluders: Sequence[str] | None = None,
        *,
        prediction: Prediction = DEFAULT_PREDICTION,
        release: float = 0.0,
        name: str = "predict_occlusions",
        **occlusion: Any,
    ) -> None:
        if not (release >= 0.0 and math.isfinite(release)):
            raise ValueError("release must be a finite time >= 0")
        self.occlusion = OcclusionAvoidance(world, targets, occluders, name=name, **occlusion)
        self.risk = OcclusionRisk(
            world,
            self.occlusion.targets,
            self.occlusion.occluders,
            horizon=prediction.horizon,
            samples=prediction.samples,
            camera_radius=prediction.camera_radius,
        )
        self.alpha = self.occlusion.alpha
        self.release = float(release)
        self.stateful = self.release > 0.0
        self.name = name
        # the shortcut of evaluate when no occlusion is predicted (quiet_release), and the
        # amplitudes it hands on (+0 each, shared from step to step: read only)
        self._quiet_ok = math.isfinite(self.alpha) and self.alpha >= 0.0
        self._rest = np.zeros(len(self.occlusion.occluders))
        self._rest.flags.writeable = False

    def inequalities(self, ctx: StepContext) -> Inequalities:
        """The line-of-sight damper of the occlusion cost (every occluder, whatever its
        predicted risk: the row itself accounts for the occluder's motion)."""
        return self.occlusion.inequalities(ctx)

    def released(self, alphas: Array, t: float, state: Any) -> Array:
        """Amplitudes (n,) after the release law: at least the previous step's minus
        ``alpha_max (t - t_prev) / release`` (``state`` = ``(t_prev, alphas_prev)``)."""
        if not self.stateful or state is None:
            return alphas
        t_prev, prev = state
        drop = self.alpha * max(t - t_prev, 0.0) / self.release
        return np.maximum(alphas, prev - drop)

    def quiet_release(self, t: float, state: Any) -> tuple[CostEval, Any] | None:
        """The step when no occlusion is predicted, if every released amplitude is +0.

        The amplitudes are then ``alpha * 0 = +0`` (``alpha`` finite and >= 0) and the
        release law keeps them there when the previous ones are at most the drop
        (``max(+0, prev - drop) = +0``): the occlusion cost skips every occluder. Returns
        ``(value and gradient, the state to hand on)``, or None (evaluate in full).
        """
        if self.stateful and state is not None:
            t_prev, prev = state
            # the amplitudes this shortcut handed on are +0, at most any drop (>= +0)
            if not (self._quiet_ok and prev is self._rest):
                drop = self.alpha * max(t - t_prev, 0.0) / self.release
                if not float(prev.max(initial=0.0)) <= drop:
                    return None
        new_state = (t, self._rest) if self.stateful else None
        return CostEval(0.0, np.zeros(6)), new_state

    def evaluate(self, ctx: StepContext) -> CostEval:
        v_prev = getattr(ctx, "v_prev", None)
        report = self.risk.predict(ctx.T_wc, v_prev, ctx.t, ctx.world)
        H = self.risk.horizon
        if self._quiet_ok and float(report.t_occlusion.min(initial=math.inf)) == math.inf:
            quiet = self.quiet_release(ctx.t, getattr(ctx, "state", None))
            if quiet is not None:
                return quiet[0]._replace(
                    metrics={
                        "occluded": 0.0,
                        "occlusion_margin": self.occlusion.d_c,
                        "time_to_occlusion": H,
                        "time_to_collision": min(report.time_to_collision, H),
                        "occlusion_alpha": 0.0,
                    },
                    state=quiet[1],
                )
        alphas = self.released(
            self.risk.amplitudes(report, self.alpha), ctx.t, getattr(ctx, "state", None)
        )
        ev = self.occlusion.evaluate_with(ctx, alphas)
        metrics = dict(ev.metrics or {})
        metrics["time_to_occlusion"] = min(report.time_to_occlusion, H)
        metrics["time_to_collision"] = min(report.time_to_collision, H)
        metrics["occlusion_alpha"] = float(alphas.max(initial=0.0))
        state = (ctx.t, alphas) if self.stateful else None
        return CostEval(ev.value, ev.gradient, metrics, state=state)


# ----------------------------------------------------------------------------- shot file


def build(
    spec: PredictOcclusionsSpec,
    world: World,
    *,
    task_objects: Iterable[str] = (),
    name: str | None = None,
    start: Pose | None = None,
) -> PredictiveOcclusionAvoidance:
    """The cost described by ``spec`` (its ``weight`` is left to the caller).

    Raises
    ------
    ValueError
        A target or occluder is not in ``world``.
    """
    return PredictiveOcclusionAvoidance(
        world,
        *refs_of(spec),
        prediction=Prediction(spec.horizon, spec.samples, spec.camera_radius),
        release=spec.release,
        **occlusion_options(spec, task_objects, name),
    )
