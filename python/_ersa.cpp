// The Python binding (`import ersa`, docs/python.md): programs, the interpreter with ports that
// Python implements, session logs as NumPy arrays, the gesture recognizer. pybind11 from Debian.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "ersa/interpreter.hpp"
#include "ersa/program_json.hpp"
#include "ersa/recognizer.hpp"
#include "ersa/session_log.hpp"
#include "ersa/validator.hpp"
#include "robot/kinematics.hpp"
#include "robot/robot_data.hpp"
#include "robot/robot_model.hpp"

namespace py = pybind11;

namespace {

// Errors of the engine's Expected<> become Python exceptions with the engine's message.
template <class T>
T value_or_raise(ersa::Expected<T> e) {
  if (!e) throw py::value_error(e.error().message);
  return std::move(*e);
}

py::object from_json(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }
nlohmann::json to_json(const py::object& o) {
  return nlohmann::json::parse(py::module_::import("json").attr("dumps")(o).cast<std::string>());
}

ersa::Pose make_pose(const std::array<double, 3>& p, const std::array<double, 4>& q_wxyz, const std::string& tool) {
  const auto t = ersa::tool_state_from_string(tool);
  if (!t) throw py::value_error("tool must be 'open' or 'closed', not '" + tool + "'");
  Eigen::Quaterniond q(q_wxyz[0], q_wxyz[1], q_wxyz[2], q_wxyz[3]);
  if (!(q.norm() > 1e-9)) throw py::value_error("quaternion must not be zero");
  return ersa::make_pose({p[0], p[1], p[2]}, q.normalized(), *t);
}
std::array<double, 3> position_of(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d p = X.translation();
  return {p.x(), p.y(), p.z()};
}
std::array<double, 4> quaternion_of(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return {q.w(), q.x(), q.y(), q.z()};
}
Eigen::Isometry3d isometry(const std::array<double, 3>& p, const std::array<double, 4>& q_wxyz) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q_wxyz[0], q_wxyz[1], q_wxyz[2], q_wxyz[3]).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return X;
}

// Ports implemented in Python (a lab's driver, or the package's KinematicDouble).
class PyRobotPort : public ersa::RobotPort {
 public:
  ersa::Pose current_pose() const override { PYBIND11_OVERRIDE_PURE(ersa::Pose, ersa::RobotPort, current_pose); }
  ersa::MoveOutcome move_to(const ersa::Pose& target) override { PYBIND11_OVERRIDE_PURE(ersa::MoveOutcome, ersa::RobotPort, move_to, target); }
  double now() const override { PYBIND11_OVERRIDE_PURE(double, ersa::RobotPort, now); }
  void wait(double seconds) override { PYBIND11_OVERRIDE_PURE(void, ersa::RobotPort, wait, seconds); }
};
class PyPerceptionPort : public ersa::PerceptionPort {
 public:
  ersa::PerceptionResult perceive() override { PYBIND11_OVERRIDE_PURE(ersa::PerceptionResult, ersa::PerceptionPort, perceive); }
};

py::dict session_dict(const ersa::session::SessionLog& log) {
  const auto n = static_cast<py::ssize_t>(log.samples.size());
  py::array_t<double> t(n), q({n, static_cast<py::ssize_t>(ersa::session::kJointCount)});
  auto tv = t.mutable_unchecked<1>();
  auto qv = q.mutable_unchecked<2>();
  py::list gripper;
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto& s = log.samples[static_cast<std::size_t>(i)];
    tv(i) = s.t;
    for (py::ssize_t j = 0; j < ersa::session::kJointCount; ++j) qv(i, j) = s.q[static_cast<std::size_t>(j)];
    if (const double* g = std::get_if<double>(&s.gripper)) gripper.append(*g);
    else gripper.append(std::string(ersa::to_string(std::get<ersa::ToolState>(s.gripper))));
  }
  py::dict header;
  header["version"] = log.header.version;
  header["robot"] = log.header.robot;
  header["rate_hz"] = log.header.rate_hz;
  header["scenario"] = log.header.scenario;
  header["seed"] = log.header.seed;
  header["source"] = log.header.source;
  header["extra"] = from_json(log.header.extra);
  py::list buttons, events, annotations;
  for (const auto& b : log.buttons) buttons.append(py::make_tuple(b.t, b.button));
  for (const auto& e : log.events) {
    py::dict d;
    d["t"] = e.t, d["kind"] = e.kind, d["data"] = from_json(e.data);
    events.append(d);
  }
  for (const auto& a : log.annotations) {
    py::dict d;
    d["t_start"] = a.t_start, d["t_end"] = a.t_end, d["intent"] = a.intent, d["data"] = from_json(a.data);
    annotations.append(d);
  }
  py::dict out;
  out["header"] = header, out["t"] = t, out["q"] = q, out["gripper"] = gripper;
  out["buttons"] = buttons, out["events"] = events, out["annotations"] = annotations;
  out["warnings"] = log.warnings;
  return out;
}

}  // namespace

PYBIND11_MODULE(_ersa, m) {
  m.doc() = "ERSA engine: programs, interpreter, session logs, gesture recognizer (docs/python.md)";

  py::enum_<ersa::MoveOutcome>(m, "MoveOutcome")
      .value("reached", ersa::MoveOutcome::Reached)
      .value("unreachable", ersa::MoveOutcome::Unreachable)
      .value("collision", ersa::MoveOutcome::Collision)
      .value("timeout", ersa::MoveOutcome::Timeout);

  py::class_<ersa::Pose>(m, "Pose", "TCP pose in the world frame (m, unit quaternion w,x,y,z) and the tool state")
      .def(py::init(&make_pose), py::arg("position"), py::arg("quaternion") = std::array<double, 4>{1, 0, 0, 0},
           py::arg("tool") = "open")
      .def_property_readonly("position", [](const ersa::Pose& p) { return position_of(p.X_world_tcp); })
      .def_property_readonly("quaternion", [](const ersa::Pose& p) { return quaternion_of(p.X_world_tcp); })
      .def_property_readonly("tool", [](const ersa::Pose& p) { return std::string(ersa::to_string(p.tool)); })
      .def("__repr__", [](const ersa::Pose& p) {
        const auto x = position_of(p.X_world_tcp);
        return "Pose(position=(" + std::to_string(x[0]) + ", " + std::to_string(x[1]) + ", " + std::to_string(x[2]) +
               "), tool='" + std::string(ersa::to_string(p.tool)) + "')";
      });

  py::class_<ersa::Detection>(m, "Detection", "an object the camera sees: class and world pose")
      .def(py::init([](std::string cls, std::array<double, 3> p, std::array<double, 4> q, double symmetry, double confidence) {
             ersa::Detection d;
             d.object_class = std::move(cls);
             d.X_world_object = isometry(p, q);
             d.symmetry_angle = symmetry, d.confidence = confidence;
             return d;
           }),
           py::arg("object_class"), py::arg("position"), py::arg("quaternion") = std::array<double, 4>{1, 0, 0, 0},
           py::arg("symmetry_angle") = 2 * M_PI, py::arg("confidence") = 1.0)
      .def_readonly("object_class", &ersa::Detection::object_class)
      .def_property_readonly("position", [](const ersa::Detection& d) { return position_of(d.X_world_object); });

  py::class_<ersa::PerceptionResult>(m, "PerceptionResult", "what one perception reports: camera pose and detections")
      .def(py::init([](std::array<double, 3> p, std::array<double, 4> q, std::vector<ersa::Detection> detections) {
             ersa::PerceptionResult r;
             r.X_world_camera = isometry(p, q);
             r.detections = std::move(detections);
             return r;
           }),
           py::arg("camera_position"), py::arg("camera_quaternion"), py::arg("detections") = std::vector<ersa::Detection>{});

  py::class_<ersa::RobotPort, PyRobotPort>(m, "RobotPort", "subclass and implement current_pose, move_to, now, wait")
      .def(py::init<>())
      .def("current_pose", &ersa::RobotPort::current_pose)
      .def("move_to", &ersa::RobotPort::move_to)
      .def("now", &ersa::RobotPort::now)
      .def("wait", &ersa::RobotPort::wait);
  py::class_<ersa::PerceptionPort, PyPerceptionPort>(m, "PerceptionPort", "subclass and implement perceive")
      .def(py::init<>())
      .def("perceive", &ersa::PerceptionPort::perceive);

  py::class_<ersa::Program>(m, "Program", "an ERSA program (immutable)")
      .def_property_readonly("name", &ersa::Program::name)
      .def_property_readonly("variables", &ersa::Program::variables)
      .def_property_readonly("states", [](const ersa::Program& p) {
        std::vector<std::string> names;
        for (const auto& s : p.states()) names.push_back(s.name);
        return names;
      })
      .def_property_readonly("transitions", [](const ersa::Program& p) {
        py::list out;
        for (const auto& t : p.transitions()) {
          py::dict d;
          d["from"] = p.valid_state(t.from) ? p.states()[static_cast<std::size_t>(t.from)].name : t.from_ref;
          d["to"] = p.valid_state(t.to) ? p.states()[static_cast<std::size_t>(t.to)].name : t.to_ref;
          d["input"] = p.describe_input(t.input);
          d["update"] = std::string(ersa::to_string(t.update.kind));
          d["rolled_loop"] = t.rolled_loop;  // the link closing a loop rolled from two iterations
          out.append(d);
        }
        return out;
      })
      .def("validate", [](const ersa::Program& p) {
        py::list out;
        for (const auto& d : ersa::validate(p)) {
          py::dict x;
          x["code"] = d.code, x["severity"] = std::string(ersa::to_string(d.severity)), x["message"] = d.message;
          if (d.state) x["state"] = p.states()[static_cast<std::size_t>(*d.state)].name;
          if (d.transition) x["transition"] = *d.transition;
          out.append(x);
        }
        return out;
      }, "the validator's diagnostics: list of dicts (code, severity, message, state, transition)")
      .def("to_json", &ersa::program_to_json);

  m.def("load_program", [](const std::string& path) { return value_or_raise(ersa::load_program_file(path)); }, py::arg("path"),
        "read a program JSON file (format ersa-program); ValueError names the file and field");
  m.def("parse_program", [](const std::string& text) { return value_or_raise(ersa::parse_program_json(text, "<string>")); },
        py::arg("text"));

  m.def("run",
        [](const ersa::Program& program, ersa::RobotPort& robot, ersa::PerceptionPort& perception, double idle_timeout,
           int max_steps, double time_limit) {
          ersa::RunOptions o;
          o.idle_timeout = idle_timeout, o.max_steps = max_steps, o.time_limit = time_limit;
          ersa::ExecutionState state = ersa::make_execution_state(program, robot.current_pose());
          const ersa::RunResult r = ersa::run(program, state, robot, perception, o);
          py::list trace;
          for (const auto& s : r.trace) {
            py::dict d;
            d["step"] = s.step, d["t"] = s.t;
            d["from"] = program.states()[static_cast<std::size_t>(s.from)].name;
            d["to"] = program.states()[static_cast<std::size_t>(s.to)].name;
            d["input"] = program.describe_input(s.input);
            d["update"] = std::string(ersa::to_string(s.update));
            d["target"] = s.target, d["moved"] = s.moved, d["outcome"] = std::string(ersa::to_string(s.outcome));
            trace.append(d);
          }
          py::dict out;
          out["end"] = std::string(ersa::to_string(r.end)), out["message"] = r.message, out["trace"] = trace;
          return out;
        },
        py::arg("program"), py::arg("robot"), py::arg("perception"), py::arg("idle_timeout") = 30.0, py::arg("max_steps") = 10000,
        py::arg("time_limit") = std::numeric_limits<double>::infinity(),
        "run a program with ports implemented in Python; returns {end, message, trace}");

  m.def("read_session", [](const std::string& path, bool tolerate_truncated) {
        ersa::session::ReadOptions o;
        o.tolerate_truncated_last_line = tolerate_truncated;
        return session_dict(value_or_raise(ersa::session::read_session_file(path, o)));
      }, py::arg("path"), py::arg("tolerate_truncated_last_line") = false,
      "a session log: header, t (N,), q (N, 7) NumPy arrays, gripper, buttons, events, annotations");

  m.def("recognize",
        [](py::array_t<double, py::array::c_style | py::array::forcecast> t, py::array_t<double, py::array::c_style | py::array::forcecast> q,
           const py::object& config, const std::string& urdf, bool all) {
          if (t.ndim() != 1 || q.ndim() != 2 || q.shape(1) != 7 || q.shape(0) != t.shape(0))
            throw py::value_error("recognize: t must be (N,) and q (N, 7)");
          ersa::RecognizerConfig c;
          if (!config.is_none()) c = value_or_raise(ersa::recognizer_config_from_json(to_json(config)));
          const auto model = ersa::robot::RobotModel::load(urdf.empty() ? ersa::robot::default_robot_urdf_path() : urdf);
          ersa::robot::RobotData data(model);
          ersa::GestureRecognizer recognizer(c);
          auto tv = t.unchecked<1>();
          auto qv = q.unchecked<2>();
          py::list out;
          auto keep = [&](const std::vector<ersa::GestureEvent>& events) {
            for (const auto& e : events)
              if (all || e.verdict == ersa::SegmentVerdict::Gesture) out.append(from_json(ersa::to_json(e)));
          };
          for (py::ssize_t i = 0; i < t.shape(0); ++i) {
            ersa::robot::Vector7d qi;
            for (int j = 0; j < 7; ++j) qi[j] = qv(i, j);
            try {
              keep(recognizer.push({tv(i), ersa::robot::X_base_tcp(model, data, qi), qi[6]}));
            } catch (const std::invalid_argument& e) {
              throw py::value_error("recognize: sample " + std::to_string(i) + ": " + e.what());
            }
          }
          keep(recognizer.finish());
          return out;
        },
        py::arg("t"), py::arg("q"), py::arg("config") = py::none(), py::arg("urdf") = "", py::arg("all") = false,
        "gestures in joint-angle samples (FK of the shipped LWR IV): list of dicts as `ersa recognize --json`");
}
