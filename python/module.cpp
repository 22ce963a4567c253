// The panoprep Python module (_panoprep): meshes as NumPy views, and the
// pipeline layer's calls (projector/pipeline) with the CLI's options and
// report fields. Long calls release the GIL, report progress to an optional
// callback and stop on Ctrl-C (meshprep::ProgressSink).
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "meshprep/clean.h"
#include "meshprep/decimate.h"
#include "meshprep/error.h"
#include "meshprep/io/mesh_io.h"
#include "meshprep/stats.h"
#include "meshprep/util/progress.h"
#include "projector/evaluate/score.h"
#include "projector/evaluate/silhouette.h"
#include "projector/image/image.h"
#include "projector/pipeline/advise.h"
#include "projector/pipeline/bake.h"
#include "projector/pipeline/check.h"
#include "projector/pipeline/prepare.h"
#include "projector/render/renderer.h"
#include "projector/render/reproject.h"
#include "projector/report/check_report.h"
#include "projector/report/evaluate_report.h"
#include "projector/report/mesh_report.h"
#include "projector/scene/layout.h"
#include "samples/sample_scene.h"

namespace py = pybind11;

namespace {

/// A bad argument (shape, dtype, value, unknown name): panoprep.UsageError.
struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// A Python exception raised by a progress callback or a pending signal,
/// carried through the library as meshprep::Cancelled.
struct Interrupt {
  std::optional<py::error_already_set> error;
};

/// Runs `f` without the GIL, its progress going to `progress` (may be None)
/// and Ctrl-C stopping it. Rethrows what the callback or the signal raised.
template <class F>
auto run_released(const py::object& progress, F&& f) {
  Interrupt interrupt;
  meshprep::ProgressSink sink([&](const std::string& label, int percent) {
    py::gil_scoped_acquire gil;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!progress.is_none()) progress(label, percent);
      return true;
    } catch (py::error_already_set& e) {
      interrupt.error = std::move(e);
      return false;
    }
  });
  try {
    py::gil_scoped_release release;
    return f();
  } catch (const meshprep::Cancelled&) {
    if (interrupt.error) throw std::move(*interrupt.error);
    throw;
  }
}

/// A dict as JSON; `name` names it in the InputError for what JSON cannot hold.
nlohmann::json to_json(const py::handle& obj, const std::string& name) {
  const py::module_ json = py::module_::import("json");
  std::string text;
  try {
    text = json.attr("dumps")(obj, py::arg("allow_nan") = false).cast<std::string>();
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_ValueError) && !e.matches(PyExc_TypeError)) throw;
    throw meshprep::InputError(name, std::string("is not JSON: ") + e.what());
  }
  return nlohmann::json::parse(text);
}

py::object to_python(const nlohmann::json& j) {
  const py::module_ json = py::module_::import("json");
  return json.attr("loads")(j.dump());
}

/// `a` as a C-contiguous (n, 3) array of T; throws UsageError naming `what` for another
/// shape, or for a dtype that is not numbers (integers when T is).
template <class T>
py::array_t<T, py::array::c_style> rows_of_three(const py::handle& a, const char* what) {
  const py::array arr = py::array::ensure(a);
  if (!arr || arr.ndim() != 2 || arr.shape(1) != 3) throw UsageError(std::string(what) + " must have shape (n, 3)");
  const char kind = arr.dtype().kind();
  const bool integer = kind == 'i' || kind == 'u';
  if (!integer && !(std::is_floating_point<T>::value && kind == 'f'))
    throw UsageError(std::string(what) + " must be of " + (std::is_floating_point<T>::value ? "numbers" : "integers") +
                     ", not dtype " + py::str(arr.dtype()).cast<std::string>());
  return py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(arr);
}

meshprep::Mesh mesh_from_arrays(const py::handle& positions, const py::handle& faces) {
  const auto p = rows_of_three<double>(positions, "positions");
  const auto f = rows_of_three<std::int64_t>(faces, "faces");
  meshprep::Mesh m;
  const auto pr = p.unchecked<2>();
  m.positions.resize(std::size_t(pr.shape(0)));
  for (py::ssize_t i = 0; i < pr.shape(0); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double v = pr(i, k);
      if (!std::isfinite(v))
        throw UsageError("positions[" + std::to_string(i) + "][" + std::to_string(k) + "] is not finite");
      m.positions[std::size_t(i)][k] = v;
    }
  }
  const auto fr = f.unchecked<2>();
  m.faces.resize(std::size_t(fr.shape(0)));
  for (py::ssize_t i = 0; i < fr.shape(0); ++i)
    for (int k = 0; k < 3; ++k) {
      const std::int64_t v = fr(i, k);
      if (v < 0 || std::size_t(v) >= m.positions.size())
        throw UsageError("faces[" + std::to_string(i) + "][" + std::to_string(k) + "] = " + std::to_string(v) +
                         " is not a vertex index (0 .. " + std::to_string(m.positions.size()) + ")");
      m.faces[std::size_t(i)][k] = static_cast<std::uint32_t>(v);
    }
  m.face_source.resize(m.faces.size());
  for (std::size_t i = 0; i < m.faces.size(); ++i) m.face_source[i] = static_cast<std::uint32_t>(i);
  m.validate();
  return m;
}

/// A zero-copy (rows, 3) view of `data`, kept alive by `owner`.
template <class T>
py::array view_of(T* data, std::size_t rows, const py::object& owner) {
  return py::array_t<T>({py::ssize_t(rows), py::ssize_t(3)}, {py::ssize_t(3 * sizeof(T)), py::ssize_t(sizeof(T))}, data,
                        owner);
}

template <class E, std::size_t N>
E choice(const meshprep::EnumTable<E, N>& table, const std::string& value, const char* what) {
  return meshprep::enum_parse_or_throw(table, value, what);  // std::invalid_argument: UsageError
}

/// `value` when it is in [0, max]; else UsageError naming `what` and the range.
double in_range(double value, double max, const char* what) {
  if (!(value >= 0 && value <= max)) {
    std::ostringstream os;
    os << what << " must be in [0, " << max << "]";
    throw UsageError(os.str());
  }
  return value;
}

projector::BlendAgreement agreement_of(double agree, double detail) {
  return {float(in_range(agree, projector::kMaxBlendAgree, "blend_agree")),
          float(in_range(detail, projector::kMaxBlendDetail, "blend_detail"))};
}

/// A Layout and where it came from (a file, or "<dict>"), for errors.
struct PyLayout {
  projector::Layout layout;
  std::string path;
};

}  // namespace

PYBIND11_MODULE(_panoprep, m) {
  m.doc() = "panoprep: meshes for spherical multi-projection (native module; import panoprep)";
  m.attr("__version__") = PANOPREP_VERSION;

  static py::exception<meshprep::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<UsageError> usage_error(m, "UsageError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const meshprep::InputError& e) {
      input_error(e.what());
    } catch (const UsageError& e) {
      usage_error(e.what());
    } catch (const std::invalid_argument& e) {
      usage_error(e.what());
    } catch (const meshprep::Cancelled&) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
    }
  });

  py::class_<meshprep::Mesh>(m, "Mesh", "A triangle mesh (positions in metres, faces as vertex indices).")
      .def(py::init(
               [](const py::object& positions, const py::object& faces) { return mesh_from_arrays(positions, faces); }),
           py::arg("positions"), py::arg("faces"),
           "A mesh from arrays: positions (n, 3) numbers, copied as float64; faces (m, 3) integer vertex indices, "
           "copied as uint32. Raises UsageError for a wrong shape or dtype, a non-finite position or an index out "
           "of range.")
      .def_property_readonly(
          "positions",
          [](py::object self) {
            auto& mesh = self.cast<meshprep::Mesh&>();
            return view_of(reinterpret_cast<double*>(mesh.positions.data()), mesh.positions.size(), self);
          },
          "float64 (n, 3), a view of the mesh's own positions (no copy; valid while the mesh lives)")
      .def_property_readonly(
          "faces",
          [](py::object self) {
            auto& mesh = self.cast<meshprep::Mesh&>();
            return view_of(reinterpret_cast<std::uint32_t*>(mesh.faces.data()), mesh.faces.size(), self);
          },
          "uint32 (m, 3), a view of the mesh's own faces (no copy)")
      .def_property_readonly("vertex_count", &meshprep::Mesh::vertex_count)
      .def_property_readonly("face_count", &meshprep::Mesh::face_count)
      .def(
          "info",
          [](const meshprep::Mesh& mesh) {
            return to_python(projector::mesh_info_json(meshprep::compute_stats(mesh), "", {}));
          },
          "Counts, bounds, attributes and topology, as `panoprep info --json` (file empty).")
      .def(
          "save",
          [](const meshprep::Mesh& mesh, const std::string& path) {
            py::gil_scoped_release release;
            meshprep::write_mesh(mesh, path);
          },
          py::arg("path"), "Writes the mesh (format by extension, atomically).")
      .def("copy", [](const meshprep::Mesh& mesh) { return meshprep::Mesh(mesh); })
      .def(
          "scaled_and_moved",
          [](const meshprep::Mesh& mesh, double scale, const std::array<double, 3>& offset) {
            meshprep::Mesh out = mesh;
            if (!(scale > 0) || !std::isfinite(scale)) throw UsageError("scale must be a positive number");
            meshprep::scale_and_move(out, scale, {offset[0], offset[1], offset[2]});
            const std::string problem = meshprep::position_range_problem(out);
            if (!problem.empty()) throw UsageError("once moved, " + problem);
            return out;
          },
          py::arg("scale") = 1.0, py::arg("offset") = std::array<double, 3>{0, 0, 0},
          "A copy with every position mapped by p -> scale p + offset, as `panoprep convert --scale --translate`.")
      .def("__repr__", [](const meshprep::Mesh& mesh) {
        return "<panoprep.Mesh " + std::to_string(mesh.vertex_count()) + " vertices, " +
               std::to_string(mesh.face_count()) + " faces>";
      });

  m.def(
      "load",
      [](const std::string& path) {
        py::gil_scoped_release release;
        return meshprep::read_mesh(path);
      },
      py::arg("path"), "Reads a mesh (.glb .gltf .obj .ply .off .stl). Raises InputError naming the file.");

  py::class_<PyLayout>(m, "Layout", "A probe layout (CONTRACT.md, 'Probe layout file').")
      .def_static(
          "load",
          [](const std::string& path) {
            return PyLayout{projector::read_layout(path), path};
          },
          py::arg("path"), "Reads and checks a layout file; image paths resolve against its folder.")
      .def_static(
          "from_dict",
          [](const py::dict& d) {
            const std::string name = "<dict>";
            return PyLayout{projector::parse_layout(to_json(d, name), name), name};
          },
          py::arg("layout"), "A layout from a dict of the file's form; relative image paths resolve against the cwd.")
      .def(
          "to_dict", [](const PyLayout& l) { return to_python(projector::layout_json(l.layout, "")); },
          "The layout as the file's dict (image paths relative to the cwd where inside it).")
      .def("save", [](const PyLayout& l, const std::string& path) { projector::write_layout(path, l.layout); })
      .def(
          "scaled_and_moved",
          [](const PyLayout& l, double scale, const std::array<double, 3>& offset) {
            if (!(scale > 0) || !std::isfinite(scale)) throw UsageError("scale must be a positive number");
            return PyLayout{projector::scaled_and_moved(l.layout, scale, {offset[0], offset[1], offset[2]}), l.path};
          },
          py::arg("scale") = 1.0, py::arg("offset") = std::array<double, 3>{0, 0, 0},
          "The layout moved with its scene, as `panoprep convert --layout`: depth maps dropped, images kept.")
      .def_property_readonly("probe_names",
                             [](const PyLayout& l) {
                               std::vector<std::string> n;
                               for (const auto& p : l.layout.probes) n.push_back(p.name);
                               return n;
                             })
      .def_property_readonly("views",
                             [](const PyLayout& l) {
                               std::vector<std::array<double, 3>> v;
                               for (const auto& p : l.layout.views) v.push_back({p.x, p.y, p.z});
                               return v;
                             })
      .def("__repr__", [](const PyLayout& l) {
        return "<panoprep.Layout " + std::to_string(l.layout.probes.size()) + " probes, " +
               std::to_string(l.layout.views.size()) + " views>";
      });

  m.def(
      "clean",
      [](const meshprep::Mesh& mesh, double weld_tolerance) {
        if (!(weld_tolerance >= 0 && weld_tolerance <= 0.1)) throw UsageError("weld_tolerance must be in [0, 0.1]");
        meshprep::Mesh out = mesh;
        meshprep::CleanOptions o;
        o.weld_tolerance = weld_tolerance;
        meshprep::CleanReport r;
        {
          py::gil_scoped_release release;
          r = meshprep::clean(out, o);
        }
        return py::make_tuple(std::move(out), to_python(projector::clean_report_json(r)));
      },
      py::arg("mesh"), py::arg("weld_tolerance") = 1e-6,
      "Welds vertices within weld_tolerance x the bounding-box diagonal and drops degenerate and duplicate faces. "
      "Returns (mesh, report).");

  m.def(
      "decimate",
      [](const meshprep::Mesh& mesh, std::size_t faces, double ratio, double max_error_deg,
         const std::optional<PyLayout>& layout, std::optional<bool> cull, int cull_samples, int cull_ring,
         const std::string& shells, bool provenance, const py::object& progress) {
        if (faces == 0 && ratio <= 0 && max_error_deg < 0) throw UsageError("give faces=N, ratio=R or max_error_deg=E");
        if (faces > 0 && ratio > 0) throw UsageError("faces and ratio exclude each other");
        if (max_error_deg > 180) throw UsageError("max_error_deg must be at most 180");
        if (cull.value_or(false) && !layout) throw UsageError("cull needs a layout");
        if (cull_samples < 0 || cull_samples > 4096) throw UsageError("cull_samples must be in [0, 4096]");
        if (cull_ring < 0 || cull_ring > 16) throw UsageError("cull_ring must be in [0, 16]");
        projector::PrepareSetup setup;
        try {
          setup.shells = meshprep::shell_options_for(shells);
        } catch (const std::invalid_argument& e) {
          throw UsageError(e.what());
        }
        setup.cull_options.walk_samples = cull_samples;
        setup.cull_options.ring = cull_ring;
        projector::PrepareOptions o;
        o.faces = faces;
        o.ratio = ratio;
        o.max_error_deg = max_error_deg;
        o.cull = cull;
        o.decimate.provenance = provenance;
        projector::Prepared p = run_released(
            progress, [&] { return projector::prepare(mesh, layout ? &layout->layout : nullptr, o, setup); });
        py::object report = to_python(projector::prepare_report(p));
        if (provenance) report["provenance"] = to_python(nlohmann::json::parse(projector::provenance_json(p.decimate)));
        return py::make_tuple(std::move(p.mesh), report);
      },
      py::arg("mesh"), py::kw_only(), py::arg("faces") = 0, py::arg("ratio") = 0.0, py::arg("max_error_deg") = -1.0,
      py::arg("layout") = py::none(), py::arg("cull") = py::none(), py::arg("cull_samples") = 8,
      py::arg("cull_ring") = 0, py::arg("shells") = "off", py::arg("provenance") = false,
      py::arg("progress") = py::none(),
      R"(Silhouette-preserving reduction, as `panoprep decimate` (docs/decimation.md).

faces: at most this many faces; ratio: keep this fraction (0, 1]; max_error_deg: no collapse above this
angle (0: lossless). layout: its probes, views and walk volumes are where a viewer can be. cull: faces no
viewer sees weigh almost nothing and what stands for them only is dropped; None (the default): whenever
a layout is given, as the command. shells: 'union', 'wrap', 'both' or 'off' (the default), as
`decimate --shells` (with faces and a layout, each shell is kept where it is better as seen). provenance:
the report gets "provenance" (for each output face, the input faces it stands for). progress: called
as progress(label, percent). Returns (mesh, report), the report as `decimate --report` writes it.)");

  m.def(
      "bake_depth",
      [](const meshprep::Mesh& mesh, const PyLayout& layout, const std::string& out_dir, const std::string& kind,
         int res, const std::string& encoding, bool scene_depth, const py::object& progress) {
        projector::BakeDepthOptions o;
        o.scene_depth = scene_depth;
        o.kind = choice(projector::kDepthKindNames, kind, "kind");
        o.encoding = choice(projector::kDepthEncodingNames, encoding, "encoding");
        o.res = res > 0 ? res : projector::default_depth_res(o.kind);
        if (o.res < 8 || o.res > 32768) throw UsageError("res must be in [8, 32768]");
        if (o.kind == projector::DepthKind::LatLong && o.res % 2) throw UsageError("res must be even for latlong");
        projector::Layout baked =
            run_released(progress, [&] { return projector::bake_depth_maps(mesh, layout.layout, out_dir, o); });
        return PyLayout{std::move(baked), out_dir + "/layout.json"};
      },
      py::arg("mesh"), py::arg("layout"), py::arg("out_dir"), py::kw_only(), py::arg("kind") = "latlong",
      py::arg("res") = 0, py::arg("encoding") = "f32", py::arg("scene_depth") = false, py::arg("progress") = py::none(),
      "One depth map a probe into out_dir, as `panoprep bake-depth` (with scene_depth=True, as its --scene-depth: "
      "the maps of the scene the colour images show); returns the layout pointing at them (also written as "
      "out_dir/layout.json).");

  m.def(
      "render",
      [](const meshprep::Mesh& mesh, const PyLayout& layout, std::optional<std::array<double, 3>> at,
         std::optional<std::string> probe, int width, const std::string& camera, int height, double fov, double yaw,
         double pitch, const std::string& mode, const std::string& visibility, int spp, int blend, double blend_agree,
         double blend_detail, double reproject, const std::string& filter, std::vector<std::string> exclude,
         int depth_res) {
        if (at.has_value() == probe.has_value()) throw UsageError("give at=(x, y, z) or probe=NAME");
        projector::Camera cam;
        if (probe) {
          const int k = layout.layout.find(*probe);
          if (k < 0) throw UsageError("probe: no probe is named '" + *probe + "'");
          cam.position = layout.layout.probes[std::size_t(k)].position;
        } else {
          cam.position = {(*at)[0], (*at)[1], (*at)[2]};
        }
        if (camera != "equirect" && camera != "pinhole")
          throw UsageError("camera: '" + camera + "' (equirect | pinhole)");
        cam.type = camera == "pinhole" ? projector::Camera::Type::Pinhole : projector::Camera::Type::Equirect;
        if (width < 8 || width > 16384) throw UsageError("width must be in [8, 16384]");
        if (cam.type == projector::Camera::Type::Equirect && width % 2) throw UsageError("width must be even");
        cam.width = width, cam.height = height, cam.vfov_deg = fov, cam.yaw_deg = yaw, cam.pitch_deg = pitch;
        projector::RendererOptions setup;
        setup.visibility = choice(projector::kVisibilityNames, visibility, "visibility");
        setup.exclude = std::move(exclude);
        for (const auto& name : setup.exclude)
          if (layout.layout.find(name) < 0) throw UsageError("exclude: no probe is named '" + name + "'");
        setup.bake_res = depth_res;
        projector::RenderOptions r;
        r.mode = choice(projector::kViewModeNames, mode, "mode");
        r.filter = choice(projector::kLookupFilterNames, filter, "filter");
        if (spp < 1 || spp > 8) throw UsageError("spp must be in [1, 8]");
        if (blend < 1 || blend > 7) throw UsageError("blend must be in [1, 7]");
        r.spp = spp, r.blend_k = blend;
        r.agreement = agreement_of(blend_agree, blend_detail);
        r.reproject = in_range(reproject, projector::kMaxReprojectRange, "reproject");
        const projector::RenderResult res = run_released(py::none(), [&] {
          const projector::MultiProbeRenderer renderer(mesh, layout.layout, setup);
          return renderer.render(cam, r);
        });
        py::array_t<float> img({py::ssize_t(res.image.height), py::ssize_t(res.image.width), py::ssize_t(3)});
        auto out = img.mutable_unchecked<3>();
        for (int y = 0; y < res.image.height; ++y)
          for (int x = 0; x < res.image.width; ++x)
            for (int c = 0; c < 3; ++c) out(y, x, c) = res.image.at(x, y)[c];
        return img;
      },
      py::arg("mesh"), py::arg("layout"), py::kw_only(), py::arg("at") = py::none(), py::arg("probe") = py::none(),
      py::arg("width") = 2048, py::arg("camera") = "equirect", py::arg("height") = 0, py::arg("fov") = 90.0,
      py::arg("yaw") = 0.0, py::arg("pitch") = 0.0, py::arg("mode") = "shaded", py::arg("visibility") = "depth",
      py::arg("spp") = 1, py::arg("blend") = 1, py::arg("blend_agree") = projector::BlendAgreement{}.agree,
      py::arg("blend_detail") = projector::BlendAgreement{}.detail, py::arg("reproject") = 0.0,
      py::arg("filter") = "footprint", py::arg("exclude") = std::vector<std::string>{}, py::arg("depth_res") = 2048,
      "The multiprobe projection of the mesh from one viewpoint, as `panoprep render`: a float32 (H, W, 3) array "
      "of linear colour (equirect: H = W / 2, row 0 at the top).");

  m.def(
      "silhouette",
      [](const meshprep::Mesh& dense, const meshprep::Mesh& simple, const PyLayout& layout, int width, int walk_samples,
         std::size_t pieces, const std::string& images, double contour_tolerance_deg, double chamfer_cap_deg,
         const py::object& progress) {
        if (width < 16 || width > 16384 || width % 2) throw UsageError("width must be even, in [16, 16384]");
        if (walk_samples < 0 || walk_samples > 10000) throw UsageError("walk_samples must be in [0, 10000]");
        projector::SilhouetteOptions o;
        o.width = width;
        o.walk_samples = walk_samples;
        o.by_piece = pieces > 0;
        o.images_dir = images;
        if (!(contour_tolerance_deg >= 0 && contour_tolerance_deg <= 180) ||
            !(chamfer_cap_deg >= 0 && chamfer_cap_deg <= 180))
          throw UsageError("contour_tolerance_deg and chamfer_cap_deg must be in [0, 180]");
        o.contour_tolerance_deg = contour_tolerance_deg;
        o.chamfer_cap_deg = chamfer_cap_deg;
        const projector::SilhouetteReport r =
            run_released(progress, [&] { return projector::silhouette(dense, simple, layout.layout, o); });
        return to_python(projector::silhouette_report_json(r, "", "", o, pieces));
      },
      py::arg("dense"), py::arg("simple"), py::arg("layout"), py::kw_only(), py::arg("width") = 1024,
      py::arg("walk_samples") = 0, py::arg("pieces") = 0, py::arg("images") = "",
      py::arg("contour_tolerance_deg") = 0.5, py::arg("chamfer_cap_deg") = 2.0, py::arg("progress") = py::none(),
      "Silhouette error of simple against dense from the layout's probes, views and walk samples, as "
      "`panoprep silhouette`: the report as a dict.");

  m.def(
      "score",
      [](const meshprep::Mesh& mesh, const PyLayout& layout, bool leave_one_out, const std::string& visibility,
         int blend, double blend_agree, double blend_detail, const std::string& images, const py::object& progress) {
        projector::ScoreOptions o;
        o.leave_one_out = leave_one_out;
        o.renderer.visibility = choice(projector::kVisibilityNames, visibility, "visibility");
        if (blend < 1 || blend > 7) throw UsageError("blend must be in [1, 7]");
        o.render.blend_k = blend;
        o.render.agreement = agreement_of(blend_agree, blend_detail);
        o.images_dir = images;
        const projector::ScoreReport r =
            run_released(progress, [&] { return projector::score(mesh, layout.path, layout.layout, o); });
        return to_python(projector::score_report_json(r, "", leave_one_out));
      },
      py::arg("mesh"), py::arg("layout"), py::kw_only(), py::arg("leave_one_out") = false,
      py::arg("visibility") = "depth", py::arg("blend") = 1, py::arg("blend_agree") = projector::BlendAgreement{}.agree,
      py::arg("blend_detail") = projector::BlendAgreement{}.detail, py::arg("images") = "",
      py::arg("progress") = py::none(),
      "Renders at each probe and compares with its colour image, as `panoprep score`: the report as a dict.");

  m.def(
      "check",
      [](const std::string& manifest, const std::string& shard, const std::string& report_dir,
         const py::object& progress) {
        const projector::CheckShard s = projector::parse_shard(shard);
        const projector::Manifest mf = projector::read_manifest(manifest);
        const projector::CheckRun run = run_released(progress, [&] { return projector::run_check(mf, s); });
        if (!report_dir.empty()) projector::write_check_reports(run, report_dir);
        return to_python(projector::check_report_json(run));
      },
      py::arg("manifest"), py::kw_only(), py::arg("shard") = "1/1", py::arg("report_dir") = "",
      py::arg("progress") = py::none(),
      "Checks an art drop against its budgets, as `panoprep check`: report.json's dict (and the files in "
      "report_dir when given). Its 'status' is 'fail' when a scene failed.");

  m.def(
      "advise",
      [](const meshprep::Mesh& mesh, const PyLayout& layout, const std::optional<meshprep::Mesh>& dense,
         const py::object& progress) {
        const projector::Advice a =
            run_released(progress, [&] { return projector::advise(mesh, dense ? &*dense : nullptr, layout.layout); });
        return to_python(projector::advice_json(a));
      },
      py::arg("mesh"), py::arg("layout"), py::kw_only(), py::arg("dense") = py::none(),
      py::arg("progress") = py::none(),
      "Settings derived per scene and probe, as `panoprep advise`: depth maps, probes, faces and image width, "
      "the report as a dict.");

  m.def(
      "write_sample",
      [](const std::string& dir, double detail, int reference_width) {
        if (!(detail > 0 && detail <= 4)) throw UsageError("detail must be in (0, 4]");
        samples::SampleOptions o;
        o.detail = detail;
        o.reference_width = reference_width;
        py::gil_scoped_release release;
        const samples::SampleFiles f = samples::write_sample(dir, o);
        return std::make_tuple(f.dense, f.simple, f.layout, f.manifest);
      },
      py::arg("dir"), py::kw_only(), py::arg("detail") = 1.0, py::arg("reference_width") = 1024,
      "Writes the sample plaza as `panoprep sample`: returns (dense, simple, layout, manifest) paths.");
}
