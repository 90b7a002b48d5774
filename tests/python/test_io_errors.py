"""Bad files give FileFormatError naming the file, and failed writes leave nothing."""

import os

import numpy as np
import pytest

import mocaplabel
from mocaplabel import _core
from mocaplabel.io import read_capture, write_capture

from io_fixtures import small_capture


@pytest.mark.parametrize("ext", [".c3d", ".trc", ".pc2", ".exr"])
def test_missing_file_names_it(tmp_path, ext):
    path = tmp_path / f"nothing{ext}"
    with pytest.raises(mocaplabel.FileFormatError, match="nothing"):
        read_capture(path)


@pytest.mark.parametrize("ext", [".c3d", ".trc", ".pc2", ".exr"])
def test_truncated_files_fail_cleanly(tmp_path, ext):
    cap = small_capture(frames=40, columns=6)
    good = tmp_path / f"good{ext}"
    write_capture(good, cap)
    data = good.read_bytes()
    # Cut anywhere short of the trailing block padding of a C3D, every read must fail.
    for cut in sorted({0, 1, 11, 31, 100, 511, 512, 600, len(data) // 2, len(data) - 600, len(data) - 5}):
        if ext == ".c3d" and cut > len(data) - 512:
            continue  # only block padding is lost
        if ext == ".trc" and cut == len(data) - 5:
            continue  # a cut inside the last number leaves a valid, shorter number: undetectable in text
        bad = tmp_path / f"cut{cut}{ext}"
        bad.write_bytes(data[:cut])
        with pytest.raises(mocaplabel.FileFormatError, match=f"cut{cut}"):
            read_capture(bad, rate=60.0)


def test_c3d_truncated_data_says_so(tmp_path):
    cap = small_capture(frames=200, columns=6)
    write_capture(tmp_path / "g.c3d", cap)
    data = (tmp_path / "g.c3d").read_bytes()
    with pytest.raises(mocaplabel.FileFormatError, match="truncated"):
        _core.read_c3d_bytes(data[: len(data) - 2048], "short.c3d")


def test_c3d_corrupt_parameter_section(tmp_path):
    cap = small_capture()
    write_capture(tmp_path / "g.c3d", cap)
    data = bytearray((tmp_path / "g.c3d").read_bytes())
    data[512 + 3] = 99  # processor byte
    with pytest.raises(mocaplabel.FileFormatError, match="processor"):
        _core.read_c3d_bytes(bytes(data), "p.c3d")
    data = bytearray((tmp_path / "g.c3d").read_bytes())
    data[1] = 0x51
    with pytest.raises(mocaplabel.FileFormatError, match="not a C3D"):
        _core.read_c3d_bytes(bytes(data), "k.c3d")


def test_random_corruption_never_crashes(tmp_path):
    cap = small_capture(frames=30, columns=5)
    write_capture(tmp_path / "g.c3d", cap)
    base = (tmp_path / "g.c3d").read_bytes()
    rng = np.random.default_rng(11)
    for _ in range(300):
        data = bytearray(base)
        for i in rng.integers(0, 1100, 6):
            data[i] = int(rng.integers(0, 256))
        try:
            d = _core.read_c3d_bytes(bytes(data), "fuzz.c3d")
        except mocaplabel.FileFormatError:
            continue
        assert d["points"].shape[1] == len(d["labels"])


def test_trc_impossible_marker_count(tmp_path):
    text = ("PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\tNumMarkers\tUnits\n60\t999999\tmm\n"
            "Frame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n1\t0\t1\t2\t3\n")
    with pytest.raises(mocaplabel.FileFormatError, match="NumMarkers"):
        _core.read_trc_bytes(text.encode(), "many.trc")


def test_pc2_impossible_counts(tmp_path):
    header = b"POINTCACHE2\0" + np.array([1, 1 << 30], "<i4").tobytes() + np.array([1, 1], "<f4").tobytes()
    path = tmp_path / "big.pc2"
    path.write_bytes(header + np.array([1 << 30], "<i4").tobytes())
    with pytest.raises(mocaplabel.FileFormatError, match="big.pc2.*truncated"):
        read_capture(path)


def test_failed_write_leaves_no_file_and_no_temporary(tmp_path):
    cap = small_capture()
    cap.labels[0] = "tab\tinside"  # TRC cannot hold it
    target = tmp_path / "out.trc"
    with pytest.raises(ValueError, match="tab"):
        write_capture(target, cap)
    assert os.listdir(tmp_path) == []


def test_failed_write_keeps_the_old_file(tmp_path):
    target = tmp_path / "out.exr"
    write_capture(target, small_capture())
    before = target.read_bytes()
    empty = mocaplabel.Capture(np.zeros((0, 1, 3), np.float32), ["A"], rate=60.0)
    with pytest.raises(ValueError, match="at least one frame"):
        write_capture(target, empty)
    assert target.read_bytes() == before
    assert os.listdir(tmp_path) == ["out.exr"]
