// The head's device session: HeadClient in degrees, as in C++. Blocking calls release the
// GIL, so a program's other threads (a camera grabber) keep running while the head moves.
#include <pybind11/chrono.h>
#include <pybind11/stl.h>

#include "headkit/device/head_client.hpp"
#include "headkit/protocol/units.hpp"
#include "numpy_views.hpp"

namespace headkit::python {
namespace {

using device::HeadClient;
using device::HeadStatus;

py::dict status_dict(const HeadStatus& st) {
  py::list axes;
  for (const auto& a : st.axes) {
    py::dict d;
    d["name"] = a.name;
    d["position_deg"] = a.position_deg;
    d["velocity_dps"] = a.velocity_dps;
    d["following_error_deg"] = a.following_error_deg;
    d["effort_percent"] = a.effort_percent;
    d["state"] = protocol::axis_state_name(static_cast<uint8_t>(a.state));
    axes.append(d);
  }
  py::dict d;
  d["firmware"] = st.firmware;
  d["board"] = st.board;
  d["loop_rate_hz"] = st.loop_rate_hz;
  d["axes"] = axes;
  d["faults"] = st.faults;
  return d;
}

py::dict recording_dict(const std::vector<device::TelemetrySample>& samples) {
  const auto n = static_cast<Eigen::Index>(samples.size());
  Array time({static_cast<py::ssize_t>(n)});
  Array position = new_rows(n, 3), velocity = new_rows(n, 3), effort = new_rows(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& s = samples[static_cast<size_t>(i)];
    time.mutable_at(i) = s.host_time_us;
    for (int a = 0; a < 3; ++a) {
      position.mutable_at(i, a) = protocol::deg_of_steps(s.telemetry.position[a]);
      velocity.mutable_at(i, a) = protocol::dps_of_telemetry_velocity(s.telemetry.velocity[a]);
      effort.mutable_at(i, a) = s.telemetry.effort[a];
    }
  }
  py::dict d;
  d["host_time_us"] = time;
  d["position_deg"] = position;
  d["velocity_dps"] = velocity;
  d["effort_percent"] = effort;
  return d;
}

std::array<double, 3> three(const std::vector<double>& v, const char* what) {
  if (v.size() != 3) throw InvalidArgument(std::string(what) + " must be three values: alt, az_left, az_right");
  return {v[0], v[1], v[2]};
}

}  // namespace

void bind_device(py::module_& m) {
  py::class_<HeadClient>(m, "HeadClient", "The head over its serial protocol: degrees in and out")
      .def(py::init([](const std::string& port, uint16_t telemetry_hz) {
             py::gil_scoped_release unlocked;
             return HeadClient::open(port, telemetry_hz);
           }),
           py::arg("port"), py::arg("telemetry_hz") = 1000,
           "open a serial port or pty (headkit-sim prints its own), handshake, start telemetry")
      .def("status", [](HeadClient& h) {
             HeadStatus st;
             {
               py::gil_scoped_release unlocked;
               st = h.status();
             }
             return status_dict(st);
           })
      .def("enable", [](HeadClient& h, uint8_t mask) { py::gil_scoped_release u; h.enable(mask); },
           py::arg("axis_mask") = 7)
      .def("disable", [](HeadClient& h, uint8_t mask) { py::gil_scoped_release u; h.disable(mask); },
           py::arg("axis_mask") = 7)
      .def("estop", [](HeadClient& h) { py::gil_scoped_release u; h.estop(); })
      .def("limits_deg", [](const HeadClient& h) {
             py::list out;
             for (int a = 0; a < 3; ++a) out.append(py::make_tuple(h.min_deg(a), h.max_deg(a)));
             return out;
           }, "[(min, max)] per axis, as the firmware reported them")
      .def("move_to", [](HeadClient& h, const std::vector<double>& target) {
             const auto t = three(target, "target_deg");
             py::gil_scoped_release u;
             h.move_to(t);
           }, py::arg("target_deg"), "a saccade to (alt, az_left, az_right) degrees; refused beyond a soft limit")
      .def("wait_settled", [](HeadClient& h, double tolerance_deg, double timeout_s) {
             device::MoveResult r;
             {
               py::gil_scoped_release u;
               r = h.wait_settled(tolerance_deg, std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000)));
             }
             py::dict d = status_dict(r.final);
             d["settle_ms"] = r.settle_ms;
             return d;
           }, py::arg("tolerance_deg") = 0.05, py::arg("timeout_s") = 3.0)
      .def("look", [](HeadClient& h, const std::string& eye, double x_px, double y_px) {
             const Eye e = eye_of(eye);
             py::gil_scoped_release u;
             return h.look(e, x_px, y_px);
           }, py::arg("eye"), py::arg("x_px"), py::arg("y_px"), "centre a pixel in one eye; the target angles, deg")
      .def("track", [](HeadClient& h, const std::vector<double>& position, const std::vector<double>& velocity,
                       double at_host_us) {
             const auto p = three(position, "position_deg"), v = three(velocity, "velocity_dps");
             py::gil_scoped_release u;
             h.track(p, v, at_host_us);
           }, py::arg("position_deg"), py::arg("velocity_dps"), py::arg("at_host_us"),
           "a pursuit target: where the axes are at host time at_host_us (see host_time_us) and how fast they move")
      .def("host_time_us", [](HeadClient& h) { return static_cast<double>(h.session().host_time_us()); },
           "the session's clock, us: the time base of track() and of recordings")
      .def("start_recording", &HeadClient::start_recording)
      .def("stop_recording", [](HeadClient& h) { return recording_dict(h.stop_recording()); },
           "every telemetry frame since start_recording(): host_time_us (N,), position_deg, velocity_dps, "
           "effort_percent (N, 3)")
      // `with HeadClient(port) as head:` switches the motors off on the way out.
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](HeadClient& h, py::object, py::object, py::object) {
        py::gil_scoped_release u;
        h.disable();
      });
}

}  // namespace headkit::python
