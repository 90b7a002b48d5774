"""Values no capture can hold are refused with an error naming the file and
the place, not turned into missing samples or written back out as garbage."""

import numpy as np
import pytest

import mocaplabel
from mocaplabel import _core
from mocaplabel.io import read_capture, write_capture

from io_fixtures import small_capture


def trc_lines(tmp_path):
    write_capture(tmp_path / "a.trc", small_capture(frames=5, columns=2))
    return (tmp_path / "a.trc").read_text().split("\n")


def data_row(lines, k):
    """The line index of the k-th data row (after the five header lines and a blank one)."""
    rows = [i for i, line in enumerate(lines) if i >= 5 and line.strip()]
    return rows[k]


def write_lines(path, lines):
    path.write_text("\n".join(lines))
    return path


@pytest.mark.parametrize("rate", ["1e300", "inf", "0", "-60", "nan"])
def test_trc_rate_that_is_no_sampling_rate(tmp_path, rate):
    lines = trc_lines(tmp_path)
    fields = lines[2].split("\t")
    fields[0] = fields[1] = rate  # DataRate and CameraRate
    bad = write_lines(tmp_path / "rate.trc", lines[:2] + ["\t".join(fields)] + lines[3:])
    with pytest.raises(mocaplabel.FileFormatError, match=r"rate\.trc.*DataRate .* is not a sampling rate"):
        read_capture(bad)


@pytest.mark.parametrize("value, problem", [("abc", "is not a number"), ("1e300", "is beyond the range"),
                                            ("-inf", "is beyond the range")])
def test_trc_coordinate_that_is_no_position(tmp_path, value, problem):
    lines = trc_lines(tmp_path)
    row = data_row(lines, 2)
    fields = lines[row].split("\t")
    fields[3] = value  # the first marker's Y
    lines[row] = "\t".join(fields)
    bad = write_lines(tmp_path / "coord.trc", lines)
    where = rf"coord\.trc.*line {row + 1}, marker M0 Y: '{value}' {problem}"
    with pytest.raises(mocaplabel.FileFormatError, match=where):
        read_capture(bad)


def test_trc_empty_and_nan_fields_are_missing_samples(tmp_path):
    lines = trc_lines(tmp_path)
    before = read_capture(tmp_path / "a.trc").present()
    row = data_row(lines, 2)
    fields = lines[row].split("\t")
    fields[2:5] = ["", "", ""]
    fields[5:8] = ["NaN", "NaN", "NaN"]
    lines[row] = "\t".join(fields)
    after = read_capture(write_lines(tmp_path / "gaps.trc", lines)).present()
    assert before[2].all() and not after[2].any()
    np.testing.assert_array_equal(after[[0, 1, 3, 4]], before[[0, 1, 3, 4]])


def test_no_file_is_written_with_a_rate_it_cannot_hold(tmp_path):
    cap = small_capture()
    cap.rate = 1e300
    for ext in (".c3d", ".trc"):
        with pytest.raises(ValueError, match="is not a sampling rate"):
            write_capture(tmp_path / f"out{ext}", cap)
        assert not (tmp_path / f"out{ext}").exists()


def c3d_parameters(data: bytes):
    """(offset, name, id) of every entry of a C3D parameter section."""
    start = (data[0] - 1) * 512 + 4
    pos, out = start, []
    while True:
        length = abs(int.from_bytes(data[pos:pos + 1], "little", signed=True))
        ident = int.from_bytes(data[pos + 1:pos + 2], "little", signed=True)
        if length == 0 or ident == 0:
            return out
        out.append((pos, data[pos + 2:pos + 2 + length].decode("latin-1"), ident))
        step = int.from_bytes(data[pos + 2 + length:pos + 4 + length], "little")
        if step == 0:
            return out
        pos += 2 + length + step


def test_c3d_error_names_a_parameter_without_a_name_by_its_place(tmp_path):
    write_capture(tmp_path / "g.c3d", small_capture())
    data = bytearray((tmp_path / "g.c3d").read_bytes())
    pos, name, _ = next(p for p in c3d_parameters(bytes(data)) if p[2] > 0)
    length = len(name)
    data[pos + 2:pos + 2 + length] = b" " * length
    data[pos + 4 + length] = 32  # a data type no C3D has
    with pytest.raises(mocaplabel.FileFormatError, match=rf"parameter \(no name, at byte {pos}\) has data type 32"):
        _core.read_c3d_bytes(bytes(data), "blank.c3d")


def test_a_template_without_extent_is_refused():
    markers = mocaplabel.markerset_from_dict({"segments": {"body": None}, "markers": {"a": "body", "b": "body"}})
    with pytest.raises(ValueError, match="within 1 mm of one point"):
        mocaplabel.SkeletonModel(markers, np.full((2, 3), 0.4))
    assert mocaplabel.SkeletonModel(markers, np.array([[0.0, 0, 1], [0.0, 0, 1.5]])).rest.shape == (2, 3)
