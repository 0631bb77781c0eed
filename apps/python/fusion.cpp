// dualheading.OnlineHeadingFilter: the live chain's causal estimator
// (nav::OnlineHeadingFilter) for navigation code in Python: push IMU, wheel
// and heading samples as they come, pop the fused states. GyroModel and the
// filter's options are plain attributes with the C++ defaults (documented in
// nav/sensors/gyro_model.h and nav/fusion/online_heading_filter.h).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "apps/python/bindings.h"
#include "dualheading/nav/fusion/online_heading_filter.h"
#include "dualheading/nav/sensors/gyro_model.h"

namespace py = pybind11;

namespace dualheading::python {
namespace {

using Filter = nav::OnlineHeadingFilter;
using FilterOptions = nav::OnlineHeadingFilterOptions;

nav::HeadingMeasurement::Status StatusOf(const std::string& name) {
  if (name == "fixed") return nav::HeadingMeasurement::Status::kFixed;
  if (name == "float") return nav::HeadingMeasurement::Status::kFloat;
  if (name == "none") return nav::HeadingMeasurement::Status::kNone;
  throw py::value_error("status must be fixed, float or none, got '" + name + "'");
}

void BindGyroModel(py::module_& m) {
  py::class_<nav::GyroModel> gyro(m, "GyroModel",
                                  "nav::GyroModel: the z gyro's noise, axis and time stamps");
  gyro.def(py::init<>())
      .def_readwrite("arw_mdps_rthz", &nav::GyroModel::arw_mdps_rthz)
      .def_readwrite("bis_dph", &nav::GyroModel::bis_dph)
      .def_readwrite("bias_correlation_time_s", &nav::GyroModel::bias_correlation_time_s)
      .def_readwrite("turn_on_bias_sigma_dps", &nav::GyroModel::turn_on_bias_sigma_dps)
      .def_readwrite("z_up", &nav::GyroModel::z_up)
      .def_property(
          "stamp", [](const nav::GyroModel& g) { return std::string(GyroStampName(g.stamp)); },
          [](nav::GyroModel& g, const std::string& name) {
            if (!nav::ParseGyroStamp(name, &g.stamp))
              throw py::value_error("stamp must be end, start or middle, got '" + name + "'");
          },
          "What an IMU sample's time stamps: the end (default), start or middle of its interval");
}

void BindFilterOptions(py::module_& m) {
  py::class_<FilterOptions> o(m, "OnlineFilterOptions", "nav::OnlineHeadingFilterOptions");
  o.def(py::init<>())
      .def_readwrite("gyro", &FilterOptions::gyro)
      .def_readwrite("output_interval_s", &FilterOptions::output_interval_s)
      .def_readwrite("fix_delay_s", &FilterOptions::fix_delay_s)
      .def_readwrite("use_wheels", &FilterOptions::use_wheels)
      .def_readwrite("wheel_circumference_m", &FilterOptions::wheel_circumference_m)
      .def_readwrite("ticks_per_revolution", &FilterOptions::ticks_per_revolution)
      .def_readwrite("standstill_speed_mps", &FilterOptions::standstill_speed_mps)
      .def_readwrite("standstill_window_s", &FilterOptions::standstill_window_s)
      .def_readwrite("use_float_fixes", &FilterOptions::use_float_fixes)
      .def_readwrite("baseline_yaw_offset_deg", &FilterOptions::baseline_yaw_offset_deg)
      .def_readwrite("heading_sigma_floor_deg", &FilterOptions::heading_sigma_floor_deg)
      .def_readwrite("fix_error_correlation_s", &FilterOptions::fix_error_correlation_s)
      .def_readwrite("fix_error_gm_sigma_deg", &FilterOptions::fix_error_gm_sigma_deg)
      .def_readwrite("fix_error_gm_time_s", &FilterOptions::fix_error_gm_time_s)
      .def_readwrite("standstill_fixes_share_error", &FilterOptions::standstill_fixes_share_error)
      .def_readwrite("fix_gate_sigma", &FilterOptions::fix_gate_sigma)
      .def_readwrite("fix_gate_min_deg", &FilterOptions::fix_gate_min_deg)
      .def_readwrite("realign_fixes", &FilterOptions::realign_fixes)
      .def_readwrite("realign_window_s", &FilterOptions::realign_window_s)
      .def(
          "check",
          [](const FilterOptions& options) {
            std::string why;
            if (!options.IsValid(&why)) throw py::value_error(why);
          },
          "Raises ValueError when invalid");
}

void BindStateAndSummary(py::module_& m) {
  py::class_<Filter::State>(m, "FusedState", "One output of OnlineHeadingFilter")
      .def_readonly("time_s", &Filter::State::time_s)
      .def_readonly("aligned", &Filter::State::aligned)
      .def_readonly("heading_deg", &Filter::State::heading_deg)
      .def_readonly("sigma_heading_deg", &Filter::State::sigma_heading_deg)
      .def_readonly("east_m", &Filter::State::east_m)
      .def_readonly("north_m", &Filter::State::north_m)
      .def_readonly("gyro_bias_dps", &Filter::State::gyro_bias_dps)
      .def_readonly("standstill", &Filter::State::standstill)
      .def_readonly("since_fix_s", &Filter::State::since_fix_s)
      .def_readonly("in_doubt", &Filter::State::in_doubt)
      .def("__repr__", [](const Filter::State& s) {
        return "FusedState(time_s=" + std::to_string(s.time_s) +
               ", heading_deg=" + std::to_string(s.heading_deg) +
               ", sigma_heading_deg=" + std::to_string(s.sigma_heading_deg) + ")";
      });
  py::class_<Filter::Summary>(m, "OnlineFilterSummary", "What OnlineHeadingFilter has done")
      .def_readonly("imu_samples", &Filter::Summary::imu_samples)
      .def_readonly("outputs", &Filter::Summary::outputs)
      .def_readonly("heading_fixes_used", &Filter::Summary::heading_fixes_used)
      .def_readonly("heading_fixes_rejected", &Filter::Summary::heading_fixes_rejected)
      .def_readonly("heading_fixes_unusable", &Filter::Summary::heading_fixes_unusable)
      .def_readonly("heading_fixes_late", &Filter::Summary::heading_fixes_late)
      .def_readonly("realignments", &Filter::Summary::realignments)
      .def_readonly("rows_in_doubt", &Filter::Summary::rows_in_doubt)
      .def_readonly("standstill_duration_s", &Filter::Summary::standstill_duration_s)
      .def_readonly("fix_nis_mean", &Filter::Summary::fix_nis_mean)
      .def_readonly("fix_innovation_lag1", &Filter::Summary::fix_innovation_lag1)
      .def("brief_report", &Filter::Summary::BriefReport)
      .def("diagnose", &Filter::Summary::Diagnose,
           "Sentences on what the fixes' innovations say about the fix error model");
}

}  // namespace

void BindFusion(py::module_& m) {
  BindGyroModel(m);
  BindFilterOptions(m);
  BindStateAndSummary(m);
  py::class_<Filter>(m, "OnlineHeadingFilter",
                     "The causal heading filter of the live chain (nav::OnlineHeadingFilter): "
                     "add samples in time order per kind, pop() the states their data allow")
      .def(py::init([](const FilterOptions& options) {
             std::string why;
             if (!options.IsValid(&why)) throw py::value_error(why);
             return Filter(options);
           }),
           py::arg("options") = FilterOptions())
      .def(
          "add_imu",
          [](Filter& f, double time_s, const Eigen::Vector3d& gyro_radps,
             const Eigen::Vector3d& accel_mps2) {
            io::ImuSample s;
            s.time_s = time_s;
            s.gyro_radps = gyro_radps;
            s.accel_mps2 = accel_mps2;
            f.AddImu(s);
          },
          py::arg("time_s"), py::arg("gyro_radps"),
          py::arg("accel_mps2") = Eigen::Vector3d(0.0, 0.0, 9.81),
          "One IMU sample: gyro [rad/s] and specific force [m/s^2], x y z")
      .def(
          "add_wheel",
          [](Filter& f, double time_s, long long left_ticks, long long right_ticks) {
            f.AddWheel({time_s, left_ticks, right_ticks});
          },
          py::arg("time_s"), py::arg("left_ticks"), py::arg("right_ticks"),
          "Cumulative rear-wheel encoder ticks")
      .def(
          "add_heading",
          [](Filter& f, double time_s, double heading_deg, double sigma_deg,
             const std::string& status) {
            nav::HeadingMeasurement h;
            h.time_s = time_s;
            h.heading_deg = heading_deg;
            h.sigma_deg = sigma_deg;
            h.status = StatusOf(status);
            f.AddHeading(h);
          },
          py::arg("time_s"), py::arg("heading_deg"), py::arg("sigma_deg"),
          py::arg("status") = "fixed",
          "A dual-GNSS heading (of the antenna baseline; the fix error model applies)")
      .def("end_imu", &Filter::EndImu)
      .def("end_wheels", &Filter::EndWheels)
      .def("end_headings", &Filter::EndHeadings)
      .def("end_all", &Filter::EndAll)
      .def("headings_silent_until", &Filter::HeadingsSilentUntil, py::arg("time_s"),
           "The heading stream is quiet up to time_s: stop waiting for it")
      .def("wheels_silent_until", &Filter::WheelsSilentUntil, py::arg("time_s"),
           "The wheel stream is quiet up to time_s: stop waiting for it")
      .def(
          "pop",
          [](Filter& f) {
            std::vector<Filter::State> out;
            f.Pop(&out);
            return out;
          },
          "The states the data so far allow (a list of FusedState)")
      .def_property_readonly("summary", &Filter::summary);
}

}  // namespace dualheading::python
