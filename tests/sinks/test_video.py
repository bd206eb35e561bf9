"""The video and contact sheet sinks: what is read back from the files is the shot.

MP4 (H.264, CRF 18, yuv420p) and GIF (one 256-colour palette per frame) are decoded and
compared with the PNG frames of the same run: frame count, duration and the first and
last frames' PSNR (MP4 >= 35 dB, GIF >= 30 dB; measured on the test board at 160x120 and
640x480: MP4 45-49 dB, GIF lossless, each frame having fewer than 256 colours). A
failure inside a sink leaves no output folder, no temporary folder, no partial video and
no ffmpeg process.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from shotkit.api import RunOptions, run_shot
from shotkit.errors import UsageError
from shotkit.sinks import video as video_mod
from shotkit.sinks.video import CONTACT_SHEET, GifEncoder, require_video

pytestmark = pytest.mark.render

DATA = Path(__file__).resolve().parents[1] / "cli" / "data"
SIZE = (160, 120)
MP4_MIN_DB, GIF_MIN_DB = 35.0, 30.0


@pytest.fixture(scope="module")
def gl() -> None:
    from shotkit.render import gl as glmod

    problem = glmod.probe()
    if problem is not None:
        pytest.skip(f"no OpenGL context can be made: {problem}")


@pytest.fixture
def shot(tmp_path: Path) -> Path:
    """``tiny.yaml`` at 25 fps for 1 s: 26 frames."""
    shutil.copy(DATA / "board.yaml", tmp_path / "board.yaml")
    text = (DATA / "tiny.yaml").read_text(encoding="utf-8")
    text = text.replace("duration: 0.5, dt: 0.01, fps: 10", "duration: 1.0, dt: 0.01, fps: 25")
    (tmp_path / "tiny.yaml").write_text(text, encoding="utf-8")
    return tmp_path / "tiny.yaml"


def psnr(a: np.ndarray, b: np.ndarray) -> float:
    mse = float(np.mean((a.astype(np.float64) - b.astype(np.float64)) ** 2))
    return float("inf") if mse == 0 else 10.0 * np.log10(255.0**2 / mse)


def png(folder: Path, k: int) -> np.ndarray:
    with Image.open(folder / "frames" / f"frame_{k:05d}.png") as im:
        return np.asarray(im.convert("RGB"))


def read_mp4(path: Path) -> tuple[dict, list[np.ndarray]]:
    import imageio_ffmpeg

    gen = imageio_ffmpeg.read_frames(str(path))
    meta = next(gen)
    w, h = meta["size"]
    return meta, [np.frombuffer(b, np.uint8).reshape(h, w, 3) for b in gen]


def read_gif(path: Path) -> tuple[list[int], list[np.ndarray]]:
    durations, frames = [], []
    with Image.open(path) as im:
        for i in range(im.n_frames):
            im.seek(i)
            durations.append(im.info["duration"])
            frames.append(np.asarray(im.convert("RGB")))
    return durations, frames


def test_mp4_has_every_frame_at_the_shot_rate_and_matches_the_pngs(
    gl: None, shot: Path, tmp_path: Path
) -> None:
    pytest.importorskip("imageio_ffmpeg")
    out, data = run_shot(shot, RunOptions(out=tmp_path / "out", size=SIZE, video="mp4"))
    n, fps = data["frames"], data["fps"]
    assert (n, fps) == (26, 25.0)
    meta, frames = read_mp4(out / "video.mp4")
    assert len(frames) == n
    assert meta["fps"] == pytest.approx(fps)
    assert meta["duration"] == pytest.approx(n / fps, abs=0.011)  # ffmpeg prints 1/100 s
    assert tuple(meta["size"]) == SIZE
    for k in (0, n - 1):
        assert psnr(frames[k], png(out, k)) >= MP4_MIN_DB
    assert "video.mp4" in data["files"] and CONTACT_SHEET in data["files"]


def test_gif_has_every_frame_and_the_shot_length(gl: None, shot: Path, tmp_path: Path) -> None:
    out, data = run_shot(
        shot, RunOptions(out=tmp_path / "out", size=SIZE, video="gif", contact_sheet=False)
    )
    n, fps = data["frames"], data["fps"]
    durations, frames = read_gif(out / "video.gif")
    assert len(frames) == n  # the camera moves: no two frames alike, none merged
    assert sum(durations) / 1000.0 == pytest.approx(n / fps, abs=0.005)
    for k in (0, n - 1):
        assert psnr(frames[k], png(out, k)) >= GIF_MIN_DB
    assert not (out / CONTACT_SHEET).exists()


def test_no_frames_renders_for_the_video_only(gl: None, shot: Path, tmp_path: Path) -> None:
    out, data = run_shot(
        shot, RunOptions(out=tmp_path / "out", size=SIZE, video="gif", frames=False)
    )
    # the summary counts the frames written in any form: the video's 26 (it said 0)
    assert not (out / "frames").exists() and data["frames"] == 26
    assert len(read_gif(out / "video.gif")[1]) == 26
    assert sorted(p.name for p in out.iterdir()) == sorted(
        [
            ".shotkit-output",
            CONTACT_SHEET,
            "summary.json",
            "trajectory.csv",
            "trajectory.npz",
            "video.gif",
            "plots",
        ]
    )


def test_frames_every_n_keeps_every_nth_png(gl: None, shot: Path, tmp_path: Path) -> None:
    out, data = run_shot(
        shot, RunOptions(out=tmp_path / "out", size=SIZE, frames_every=10, plots=False)
    )
    names = sorted(p.name for p in (out / "frames").iterdir())
    assert names == ["frame_00000.png", "frame_00010.png", "frame_00020.png"]
    assert data["frames"] == 3 and not (out / CONTACT_SHEET).exists()


def test_the_contact_sheet_shows_frames_on_a_grid(gl: None, shot: Path, tmp_path: Path) -> None:
    out, _ = run_shot(shot, RunOptions(out=tmp_path / "out", size=SIZE, contact_sheet=True))
    with Image.open(out / CONTACT_SHEET) as im:
        # 12 thumbnails of 160x120 on 4 columns, 3 rows, 6 px apart, labels and title
        assert im.size == (4 * 166 + 6, 22 + 3 * (120 + 16 + 6) + 6)


@pytest.mark.parametrize("fmt", ["mp4", "gif"])
def test_a_failure_inside_the_video_sink_leaves_nothing(
    gl: None, shot: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, fmt: str
) -> None:
    """Raised at the 10th frame, while ffmpeg is writing: no folder, no partial video,
    no temporary folder, no ffmpeg left running."""
    if fmt == "mp4":
        pytest.importorskip("imageio_ffmpeg")
    cls = video_mod.Mp4Encoder if fmt == "mp4" else video_mod.GifEncoder
    real_add = cls.add
    started: list[object] = []

    def add(self, k: int, rgb: np.ndarray) -> None:
        if k == 10:
            started.append(getattr(self, "_gen", None))
            raise RuntimeError("disk gone")
        real_add(self, k, rgb)

    monkeypatch.setattr(cls, "add", add)
    target = tmp_path / "out" / "tiny"
    with pytest.raises(RuntimeError, match="disk gone"):
        run_shot(shot, RunOptions(out=target, size=SIZE, video=fmt))
    assert started and not target.exists()
    assert list((tmp_path / "out").iterdir()) == []
    if fmt == "mp4":
        assert started[0] is not None  # ffmpeg had started, and was closed by abort
        assert not list(tmp_path.rglob("*.mp4"))
        assert not _ffmpeg_children()


def _ffmpeg_children() -> list[int]:
    """Child processes of this one whose command is ffmpeg (Linux ``/proc``)."""
    import os

    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            text = stat.read_text()
        except OSError:
            continue
        comm, rest = text[text.index("(") + 1 : text.rindex(")")], text[text.rindex(")") + 2 :]
        if "ffmpeg" in comm and int(rest.split()[1]) == os.getpid():
            found.append(int(stat.parent.name))
    return found


def test_mp4_without_imageio_ffmpeg_is_one_line_install_shotkit_video(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # import fails
    with pytest.raises(UsageError, match=r"install shotkit\[video\]") as err:
        require_video("mp4")
    assert "\n" not in str(err.value) and err.value.exit_code == 2
    require_video("gif")  # Pillow's: nothing to install


def test_gif_durations_are_whole_hundredths_summing_to_the_length(tmp_path: Path) -> None:
    enc = GifEncoder(tmp_path, 24.0)
    d = enc.durations_ms(48)
    assert set(d) <= {40, 50} and sum(d) == 2000
    with pytest.raises(UsageError, match="over the 50"):
        GifEncoder(tmp_path, 60.0)
    with pytest.raises(UsageError, match="expected one of mp4, gif"):
        require_video("avi")


def _noise(n: int) -> list[np.ndarray]:
    rng = np.random.default_rng(0)  # incompressible: the file grows with every frame
    return [rng.integers(0, 255, (120, 160, 3), dtype=np.uint8) for _ in range(n)]


def test_an_ffmpeg_failure_is_one_oserror_and_nothing_on_stderr(
    tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    """ffmpeg cannot make the file (its folder is gone): its own lines no longer reach
    the terminal; one OSError with ffmpeg's last line, and no file."""
    import errno

    pytest.importorskip("imageio_ffmpeg")
    from shotkit.sinks.video import Mp4Encoder

    enc = Mp4Encoder(tmp_path / "gone", 10.0)
    with pytest.raises(OSError) as caught:
        for k, rgb in enumerate(_noise(5)):
            enc.add(k, rgb)
        enc.finish()
    assert caught.value.errno == errno.EIO
    assert str(caught.value.strerror).startswith("ffmpeg: ")
    assert "No such file or directory" in str(caught.value.strerror)
    assert "\n" not in str(caught.value) and "FFMPEG COMMAND" not in str(caught.value)
    assert capfd.readouterr().err == ""
    assert list(tmp_path.iterdir()) == []


@pytest.fixture
def tiny_disk(tmpfs):
    """A 64 KiB tmpfs (root only: skipped where mounting is not permitted)."""
    return tmpfs("size=64k")


def test_mp4_onto_a_full_disk_is_enospc_not_a_truncated_file(
    tiny_disk: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    """ffmpeg ran out of space: it printed six lines of its own and the encoder said the
    (truncated) video was written. Now ENOSPC, which the output folder reports as for
    any full disk, and no file."""
    import errno

    pytest.importorskip("imageio_ffmpeg")
    from shotkit.sinks.video import Mp4Encoder

    enc = Mp4Encoder(tiny_disk, 25.0)
    with pytest.raises(OSError) as caught:
        for k, rgb in enumerate(_noise(60)):
            enc.add(k, rgb)
        enc.finish()
    assert caught.value.errno == errno.ENOSPC
    assert caught.value.filename == str(tiny_disk / "video.mp4")
    assert capfd.readouterr().err == ""
    assert list(tiny_disk.iterdir()) == []
