"""The sink interface: registry by name, stages, the helper thread, the marker's list."""

from __future__ import annotations

import json
import threading
from dataclasses import replace
from pathlib import Path
from typing import ClassVar

import pytest

from shotkit.outdir import MARKER, output_folder, write_marker
from shotkit.sim.simulate import simulate
from shotkit.sinks import (
    BaseSink,
    OutputPlan,
    RenderJob,
    known_sinks,
    register,
    sink_class,
    write_outputs,
)
from shotkit.sinks import base as sinks_base


@pytest.fixture
def job(make_positioning_plan) -> RenderJob:
    plan = make_positioning_plan()
    return RenderJob(
        trajectory=simulate(plan),
        plan=plan,
        outputs=OutputPlan(size=(64, 48), plots=False, visibility_threshold=0.5),
    )


@pytest.fixture
def toy_registry(monkeypatch: pytest.MonkeyPatch) -> dict[str, type]:
    """The registry, restored after the test (toy sinks do not leak into other tests)."""
    registry = dict(sinks_base._REGISTRY)
    monkeypatch.setattr(sinks_base, "_REGISTRY", registry)
    return registry


@pytest.fixture
def only_toys(monkeypatch: pytest.MonkeyPatch) -> dict[str, type]:
    """An empty registry for the test's toy sinks alone (restored after)."""
    registry: dict[str, type] = {}
    monkeypatch.setattr(sinks_base, "_REGISTRY", registry)
    return registry


def test_the_standard_sinks_are_registered() -> None:
    assert known_sinks() == [
        "camera",
        "contact_sheet",
        "csv",
        "frames",
        "gltf",
        "npz",
        "plots",
        "summary",
        "usd",
        "video",
    ]
    assert sink_class("csv").name == "csv"


def test_an_unknown_sink_names_the_known_ones() -> None:
    with pytest.raises(KeyError, match="unknown sink 'mpeg'; known: camera, contact_sheet, csv"):
        sink_class("mpeg")


def test_a_name_is_registered_once(toy_registry) -> None:
    class Again:
        name: ClassVar[str] = "csv"
        stage: ClassVar[int] = 0
        background: ClassVar[bool] = False

        def write(self, job: RenderJob, folder: Path) -> list[str]:
            return []

    with pytest.raises(ValueError, match="sink 'csv' registered twice"):
        register(Again)


def test_a_registered_toy_sink_writes_its_file_and_the_marker_and_summary_list_it(
    toy_registry, job, tmp_path: Path
) -> None:
    """A sink that says nothing of when it is wanted runs on every run (``BaseSink``)."""

    @register
    class Toy(BaseSink):
        name: ClassVar[str] = "toy"

        def write(self, job: RenderJob, folder: Path) -> list[str]:
            (folder / "toy.txt").write_text(job.plan.name, encoding="utf-8")
            return ["toy.txt"]

    assert job.outputs.sinks == ("csv", "npz", "summary", "toy")
    final = tmp_path / "out"
    with output_folder(final, "shot") as tmp:
        done = write_outputs(job, tmp)
        write_marker(tmp, "shot", done.written)
    files = ["summary.json", "toy.txt", "trajectory.csv", "trajectory.npz"]
    assert sorted(done.written) == files
    assert (final / "toy.txt").read_text(encoding="utf-8") == job.plan.name
    marker = json.loads((final / MARKER).read_text(encoding="utf-8"))
    assert marker["files"] == files
    summary = json.loads((final / "summary.json").read_text(encoding="utf-8"))
    assert summary["files"] == files
    assert summary["frames"] == 0


def test_a_sink_runs_when_the_output_plan_wants_it(toy_registry, job, tmp_path: Path) -> None:
    @register
    class Wide(BaseSink):
        name: ClassVar[str] = "wide"

        @classmethod
        def wanted(cls, outputs: OutputPlan) -> bool:
            return outputs.size[0] > 100

        def write(self, job: RenderJob, folder: Path) -> list[str]:
            (folder / "wide.txt").write_text("x", encoding="utf-8")
            return ["wide.txt"]

    assert "wide" not in job.outputs.sinks
    assert "wide.txt" not in write_outputs(job, tmp_path).written
    wide = replace(job, outputs=replace(job.outputs, size=(640, 480)))
    assert "wide" in wide.outputs.sinks
    (tmp_path / "w").mkdir()
    assert "wide.txt" in write_outputs(wide, tmp_path / "w").written


def test_a_sink_sees_the_files_of_earlier_stages_only(only_toys, job, tmp_path: Path) -> None:
    seen: dict[str, tuple[str, ...]] = {}

    def sink(sink_name: str, sink_stage: int, background: bool = False) -> type:
        class S(BaseSink):
            name: ClassVar[str] = sink_name
            stage: ClassVar[int] = sink_stage

            def write(self, job: RenderJob, folder: Path) -> list[str]:
                seen[self.name] = job.written
                (folder / f"{self.name}.txt").write_text("x", encoding="utf-8")
                return [f"{self.name}.txt"]

        S.background = background
        return register(S)

    sink("late", 1)
    sink("early", 0)
    sink("beside", 0, background=True)
    done = write_outputs(job, tmp_path)
    assert seen["early"] == () and seen["beside"] == ()
    assert sorted(seen["late"]) == ["beside.txt", "early.txt"]
    assert sorted(done.written) == ["beside.txt", "early.txt", "late.txt"]


def test_background_sinks_run_in_the_helper_thread_beside_the_others(
    only_toys, job, tmp_path: Path
) -> None:
    """The background sink starts first and runs while the foreground one waits for it:
    this only finishes if the two run at the same time."""
    started = threading.Event()
    threads: dict[str, str] = {}

    @register
    class Beside(BaseSink):
        name: ClassVar[str] = "beside"
        stage: ClassVar[int] = 0
        background: ClassVar[bool] = True

        def write(self, job: RenderJob, folder: Path) -> list[str]:
            threads["beside"] = threading.current_thread().name
            started.set()
            return []

    @register
    class Here(BaseSink):
        name: ClassVar[str] = "here"
        stage: ClassVar[int] = 0
        background: ClassVar[bool] = False

        def write(self, job: RenderJob, folder: Path) -> list[str]:
            threads["here"] = threading.current_thread().name
            assert started.wait(timeout=10), "the background sink did not run meanwhile"
            return []

    write_outputs(job, tmp_path)
    assert threads["here"] == threading.current_thread().name != threads["beside"]


def test_a_job_that_forks_workers_runs_background_sinks_after(
    only_toys, job, tmp_path: Path
) -> None:
    order: list[str] = []

    for sink_name, bg in (("frames", False), ("beside", True)):

        class S(BaseSink):
            name: ClassVar[str] = sink_name
            background: ClassVar[bool] = bg

            def write(self, job: RenderJob, folder: Path) -> list[str]:
                order.append(self.name)
                return []

        only_toys[sink_name] = S
    forking = replace(job, outputs=replace(job.outputs, frame_every=1), workers=2)
    assert forking.forks
    write_outputs(forking, tmp_path)
    assert order == ["frames", "beside"]
