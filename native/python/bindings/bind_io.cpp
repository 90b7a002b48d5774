// File formats: C3D, TRC, PC2 and EXR point caches. Readers return a dict of
// the capture's fields whose arrays own the C++ buffers (no copy); writers
// take the fields of a mocaplabel.Capture. The GIL is released around all
// file work.
#include <cmath>
#include <functional>
#include <string>
#include <utility>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "mocaplabel/io/c3d.hpp"
#include "mocaplabel/io/exr.hpp"
#include "mocaplabel/io/pc2.hpp"
#include "mocaplabel/io/trc.hpp"

namespace mocaplabel::bindings {
namespace {

// Names from files are usually ASCII or UTF-8; older files use Latin-1, which
// maps every byte, so a name never fails to decode.
py::list names(const std::vector<std::string>& v) {
  py::list out;
  for (const auto& s : v) {
    PyObject* o = PyUnicode_DecodeUTF8(s.data(), static_cast<Py_ssize_t>(s.size()), nullptr);
    if (!o) {
      PyErr_Clear();
      o = PyUnicode_DecodeLatin1(s.data(), static_cast<Py_ssize_t>(s.size()), nullptr);
    }
    if (!o) throw py::error_already_set();
    out.append(py::reinterpret_steal<py::str>(o));
  }
  return out;
}

// A carried C3D parameter as a plain tuple: (group, group_description, name,
// description, type, dims, data bytes, names_points). Python only passes it on.
py::tuple carried_tuple(const io::C3dCarriedParameter& p) {
  return py::make_tuple(names({p.group})[0], names({p.group_description})[0], names({p.name})[0],
                        names({p.description})[0], p.type, p.dims,
                        py::bytes(reinterpret_cast<const char*>(p.data.data()), p.data.size()), p.names_points);
}

io::C3dCarriedParameter carried_from(const py::handle& item) {
  auto t = item.cast<py::tuple>();
  if (t.size() != 8) throw InvalidArgument("a carried C3D parameter is an 8-tuple");
  io::C3dCarriedParameter p;
  p.group = t[0].cast<std::string>();
  p.group_description = t[1].cast<std::string>();
  p.name = t[2].cast<std::string>();
  p.description = t[3].cast<std::string>();
  p.type = t[4].cast<int>();
  p.dims = t[5].cast<std::vector<int>>();
  const std::string data = t[6].cast<py::bytes>();
  p.data.assign(data.begin(), data.end());
  p.names_points = t[7].cast<bool>();
  std::size_t elements = 1;
  for (int d : p.dims) {
    if (d < 0 || d > 255) throw InvalidArgument("C3D parameter " + p.name + ": a dimension is 0-255");
    elements *= static_cast<std::size_t>(d);
  }
  if ((p.type != -1 && p.type != 1 && p.type != 2 && p.type != 4) ||
      elements * static_cast<std::size_t>(std::abs(p.type)) != p.data.size())
    throw InvalidArgument("C3D parameter " + p.name + ": its data does not match its type and dimensions");
  return p;
}

py::dict to_dict(io::Capture&& c) {
  py::dict d;
  const auto frames = static_cast<py::ssize_t>(c.frames), columns = static_cast<py::ssize_t>(c.columns);
  d["points"] = to_numpy(std::move(c.xyz), {frames, columns, 3});
  if (c.residuals.empty()) d["residuals"] = py::none();
  else d["residuals"] = to_numpy(std::move(c.residuals), {frames, columns});
  d["labels"] = names(c.labels);
  d["descriptions"] = names(c.descriptions);
  d["rate"] = c.rate;
  d["first_frame"] = c.first_frame;
  d["up_axis"] = std::string(1, c.up_axis);
  d["units"] = names({c.units})[0];
  if (c.confidence.empty()) d["confidence"] = py::none();
  else d["confidence"] = to_numpy(std::move(c.confidence), {frames, columns});
  d["screen"] = py::make_tuple(c.x_screen, c.y_screen);
  py::list carried;
  for (const auto& p : c.c3d_parameters) carried.append(carried_tuple(p));
  d["c3d_parameters"] = carried;
  return d;
}

// A (frames, columns) float array argument, or nothing for None.
std::vector<float> per_sample(const py::object& values, const FloatArray& points, const char* what) {
  if (values.is_none()) return {};
  auto r = values.cast<FloatArray>();
  if (r.ndim() != 2 || r.shape(0) != points.shape(0) || r.shape(1) != points.shape(1))
    throw InvalidArgument(std::string(what) + " must have shape (frames, columns) like points");
  return std::vector<float>(r.data(), r.data() + r.size());
}

io::Capture from_args(const FloatArray& points, std::vector<std::string> labels, double rate, std::int64_t first_frame,
                      const py::object& residuals, const std::string& up_axis, std::string units,
                      std::vector<std::string> descriptions, const py::object& confidence,
                      std::pair<std::string, std::string> screen, const py::list& c3d_parameters) {
  PointFrames view = point_frames(points);
  io::Capture c;
  c.frames = view.frames;
  c.columns = view.points;
  c.xyz.assign(view.xyz, view.xyz + view.frames * view.points * 3);
  c.residuals = per_sample(residuals, points, "residuals");
  c.confidence = per_sample(confidence, points, "confidence");
  c.x_screen = std::move(screen.first);
  c.y_screen = std::move(screen.second);
  for (const auto& item : c3d_parameters) c.c3d_parameters.push_back(carried_from(item));
  c.labels = std::move(labels);
  c.descriptions = std::move(descriptions);
  c.rate = rate;
  c.first_frame = first_frame;
  if (up_axis != "Y" && up_axis != "Z") throw InvalidArgument("up_axis must be 'Y' or 'Z'");
  c.up_axis = up_axis[0];
  c.units = std::move(units);
  io::validate(c);
  return c;
}

template <class Reader>
py::dict read_released(Reader&& read) {
  io::Capture c;
  {
    py::gil_scoped_release release;
    c = read();
  }
  return to_dict(std::move(c));
}

// Writers take the name the file will be known by (a TRC's header names it),
// "" for the path's own: the caller may write a temporary file to rename.
using Writer = std::function<void(const std::string&, const io::Capture&, const std::string&)>;

void def_writer(py::module_& m, const char* name, Writer write, const char* doc) {
  m.def(
      name,
      [write](const std::string& path, const FloatArray& points, std::vector<std::string> labels, double rate,
              std::int64_t first_frame, const py::object& residuals, const std::string& up_axis, std::string units,
              std::vector<std::string> descriptions, const py::object& confidence,
              std::pair<std::string, std::string> screen, const py::list& c3d_parameters, std::string file_name) {
        io::Capture c = from_args(points, std::move(labels), rate, first_frame, residuals, up_axis, std::move(units),
                                  std::move(descriptions), confidence, std::move(screen), c3d_parameters);
        py::gil_scoped_release release;
        write(path, c, file_name);
      },
      py::arg("path"), py::arg("points"), py::arg("labels"), py::arg("rate"), py::arg("first_frame") = 1,
      py::arg("residuals") = py::none(), py::arg("up_axis") = "Z", py::arg("units") = "mm",
      py::arg("descriptions") = std::vector<std::string>{}, py::arg("confidence") = py::none(),
      py::arg("screen") = std::pair<std::string, std::string>{}, py::arg("c3d_parameters") = py::list(),
      py::arg("name") = "", doc);
}

constexpr const char* kReturns =
    "\n\nReturns a dict: points (frames, columns, 3) float32 metres, NaN = missing; residuals (frames, columns) "
    "float32 metres (a measured sample's fit error, 0 = filled, negative = missing) or None; confidence "
    "(frames, columns) float32 or None; labels, descriptions (list[str]); rate (Hz); first_frame (int); "
    "up_axis ('Y' or 'Z', as the file gives it); screen (C3D X_SCREEN, Y_SCREEN or ''); units (the file's "
    "length unit); c3d_parameters (the source parameters a C3D writer carries through, as 8-tuples). The "
    "arrays own the reader's buffers (no copy). Raises FileFormatError naming the file when it is missing, truncated "
    "or corrupt.";

constexpr const char* kWriterArgs =
    "\n\npoints: (frames, columns, 3) float32 metres, NaN = missing; labels: one per column; rate: Hz; "
    "first_frame: number of the first frame; residuals: None or (frames, columns) float32 metres, negative = "
    "missing; up_axis: 'Y' or 'Z'; units: 'mm' or 'm' for the formats that store a unit; descriptions: [] or one "
    "per column; confidence: None or (frames, columns) float32; screen: C3D (X_SCREEN, Y_SCREEN); "
    "c3d_parameters: as a reader returns them; name: the file name a header gives (default: the path's). "
    "Points are copied once. Raises ValueError for bad shapes, FileFormatError when the file cannot be written.";

}  // namespace

void define_io(py::module_& m) {
  m.def(
      "read_c3d", [](const std::string& path) { return read_released([&] { return io::read_c3d(path); }); },
      py::arg("path"),
      (std::string("Reads a C3D file (Intel, DEC or MIPS; integer or float data; analog data skipped). "
                   "Residuals are |POINT:SCALE| times the residual byte; all-zero coordinates count as missing.") +
       kReturns)
          .c_str());
  m.def(
      "read_c3d_bytes",
      [](const py::bytes& data, const std::string& name) {
        std::string buffer = data;  // a copy, so the GIL can go
        return read_released([&] {
          return io::read_c3d_bytes(reinterpret_cast<const std::uint8_t*>(buffer.data()), buffer.size(), name);
        });
      },
      py::arg("data"), py::arg("name") = "<bytes>",
      (std::string("Reads C3D from bytes; `name` stands for the file in error messages.") + kReturns).c_str());
  m.def(
      "read_trc", [](const std::string& path) { return read_released([&] { return io::read_trc(path); }); },
      py::arg("path"),
      (std::string("Reads a TRC file (tab-separated; empty fields = missing; units mm, cm or m; up axis Y).") +
       kReturns)
          .c_str());
  m.def(
      "read_trc_bytes",
      [](const py::bytes& data, const std::string& name) {
        std::string buffer = data;
        return read_released([&] { return io::read_trc_bytes(buffer.data(), buffer.size(), name); });
      },
      py::arg("data"), py::arg("name") = "<bytes>",
      (std::string("Reads TRC from bytes; `name` stands for the file in error messages.") + kReturns).c_str());
  m.def(
      "read_pc2",
      [](const std::string& path, double rate) { return read_released([&] { return io::read_pc2(path, rate); }); },
      py::arg("path"), py::arg("rate"),
      (std::string("Reads a PC2 point cache. The file holds no names (points become P1, P2, ...) and no rate in Hz: "
                   "`rate` gives it. NaN coordinates are missing samples.") +
       kReturns)
          .c_str());
  m.def(
      "read_exr",
      [](const std::string& path, double default_rate) {
        return read_released([&] { return io::read_exr(path, default_rate); });
      },
      py::arg("path"), py::arg("default_rate"),
      (std::string("Reads an EXR point cache (one row per frame, one pixel per point, RGB = xyz metres, A = 0 or "
                   "NaN = missing). Labels, rate, first frame and up axis come from its mocaplabel:* attributes; "
                   "`default_rate` is used when it has none.") +
       kReturns)
          .c_str());
  auto ignore_name = [](void (*write)(const std::string&, const io::Capture&)) {
    return [write](const std::string& path, const io::Capture& c, const std::string&) { write(path, c); };
  };
  def_writer(m, "write_c3d", ignore_name(&io::write_c3d),
             (std::string("Writes a float, Intel C3D file in mm (or m when units='m'). Residual words: -1 = missing, "
                          "else round(residual / |POINT:SCALE|), |POINT:SCALE| = 0.1 mm unless 1 % of the residuals "
                          "exceed 25.5 mm; a positive residual never rounds to 0, which means 'filled'. The "
                          "confidence goes to one analog channel per point; c3d_parameters are written back.") +
              kWriterArgs)
                 .c_str());
  def_writer(
      m, "write_trc",
      [](const std::string& path, const io::Capture& c, const std::string& name) { io::write_trc(path, c, name); },
      (std::string("Writes a TRC file in mm (or m) in OpenSim's layout; missing samples are three NaN "
                   "fields; residuals and confidence are not stored.") +
       kWriterArgs)
          .c_str());
  def_writer(m, "write_pc2", ignore_name(&io::write_pc2),
             (std::string("Writes a PC2 point cache (start frame = first_frame, sampling 1); missing samples are "
                          "NaN. Labels, rate and residuals are not stored.") +
              kWriterArgs)
                 .c_str());
  def_writer(m, "write_exr", ignore_name(&io::write_exr),
             (std::string("Writes an EXR point cache (FLOAT RGBA, ZIP): one row per frame, one pixel per point, "
                          "A = 0 and NaN xyz for missing samples; labels, rate, first frame and up axis as "
                          "attributes. Residuals are not stored.") +
              kWriterArgs)
                 .c_str());
}

}  // namespace mocaplabel::bindings
