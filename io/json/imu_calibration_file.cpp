// ImuCalibrationFile: the JSON calibration format of imu_calibration_file.h on
// nlohmann::json; content errors name the key path.
#include "dualheading/io/json/imu_calibration_file.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "dualheading/io/constants.h"
#include "dualheading/io/diagnostics.h"
#include "dualheading/io/json/json_key_reader.h"

namespace dualheading::io {
namespace {

using nlohmann::json;

class Reader : public JsonKeyReader {
 public:
  using JsonKeyReader::JsonKeyReader;

  const json& Required(const json& j, const std::string& path, const std::string& key) const {
    if (!j.contains(key)) Fail(path + "." + key, "missing");
    return j.at(key);
  }

  double Finite(const json& v, const std::string& path) const {
    if (!v.is_number()) Fail(path, "must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail(path, "must be finite");
    return x;
  }

  Eigen::Vector3d Vector(const json& v, const std::string& path) const {
    if (!v.is_array() || v.size() != 3) Fail(path, "must be an array of 3 numbers");
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) out[i] = Finite(v[i], path + "[" + std::to_string(i) + "]");
    return out;
  }

  Eigen::Matrix3d CrossAxis(const json& v, const std::string& path) const {
    if (!v.is_array() || v.size() != 3) Fail(path, "must be a 3x3 array (3 rows of 3 numbers)");
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r) {
      const std::string row = path + "[" + std::to_string(r) + "]";
      if (!v[r].is_array() || v[r].size() != 3)
        Fail(row, "must be a row of 3 numbers (the matrix is 3x3)");
      for (int c = 0; c < 3; ++c) m(r, c) = Finite(v[r][c], row + "[" + std::to_string(c) + "]");
    }
    for (int i = 0; i < 3; ++i)
      if (m(i, i) != 0.0)
        Fail(path, "diagonal must be 0 (the scale error belongs in scale_factor_error)");
    if (m.cwiseAbs().maxCoeff() >= ImuCalibrationFile::kMaxRelativeError)
      Fail(path, "entries must be below 0.5 in magnitude (dimensionless, not percent or ppm)");
    return m;
  }

  Eigen::Vector3d ScaleError(const json& j, const std::string& path) const {
    const std::string key = path + ".scale_factor_error";
    const Eigen::Vector3d s = Vector(Required(j, path, "scale_factor_error"), key);
    if (s.cwiseAbs().maxCoeff() >= ImuCalibrationFile::kMaxRelativeError)
      Fail(key, "entries must be below 0.5 in magnitude (dimensionless, not percent or ppm)");
    return s;
  }

  ImuCalibration Sensor(const json& j, const std::string& path) const {
    CheckKeys(j, path, {"id", "gyro", "accel"});
    ImuCalibration c;
    const json& id = Required(j, path, "id");
    if (!id.is_string() || id.get<std::string>().empty())
      Fail(path + ".id", "must be a non-empty string");
    c.id = id.get<std::string>();

    const std::string gp = path + ".gyro";
    const json& g = Required(j, path, "gyro");
    CheckKeys(g, gp, {"offset_dps", "offset_radps", "scale_factor_error", "cross_axis"});
    const bool dps = g.contains("offset_dps"), radps = g.contains("offset_radps");
    if (dps == radps) Fail(gp + ".offset_dps", "give exactly one of offset_dps and offset_radps");
    c.gyro_offset_radps = dps ? Vector(g.at("offset_dps"), gp + ".offset_dps") * kDegToRad
                              : Vector(g.at("offset_radps"), gp + ".offset_radps");
    c.gyro_scale_factor_error = ScaleError(g, gp);
    c.gyro_cross_axis = CrossAxis(Required(g, gp, "cross_axis"), gp + ".cross_axis");

    if (j.contains("accel")) {
      const std::string ap = path + ".accel";
      const json& a = j.at("accel");
      CheckKeys(a, ap, {"offset_mps2", "scale_factor_error", "cross_axis"});
      c.has_accel = true;
      c.accel_offset_mps2 = Vector(Required(a, ap, "offset_mps2"), ap + ".offset_mps2");
      c.accel_scale_factor_error = ScaleError(a, ap);
      c.accel_cross_axis = CrossAxis(Required(a, ap, "cross_axis"), ap + ".cross_axis");
    }
    return c;
  }

  std::vector<ImuCalibration> Parse(const json& root) const {
    CheckKeys(root, "(root)", {"format", "version", "sensors"});
    if (root.contains("format") && root.at("format") != ImuCalibrationFile::kFormatName)
      Fail("format", std::string("must be \"") + ImuCalibrationFile::kFormatName + "\"");
    if (root.contains("version") && root.at("version") != 1) Fail("version", "must be 1");
    if (!root.contains("sensors")) Fail("sensors", "missing");
    const json& list = root.at("sensors");
    if (!list.is_array() || list.empty()) Fail("sensors", "must be a non-empty array");
    std::vector<ImuCalibration> out;
    std::set<std::string> ids;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = "sensors[" + std::to_string(i) + "]";
      out.push_back(Sensor(list[i], path));
      if (!ids.insert(out.back().id).second) Fail(path + ".id", "duplicate id " + out.back().id);
    }
    return out;
  }
};

}  // namespace

Eigen::Matrix3d ImuCalibration::GyroDistortion() const {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity() + gyro_cross_axis;
  m.diagonal() += gyro_scale_factor_error;
  return m;
}

Eigen::Matrix3d ImuCalibration::AccelDistortion() const {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity() + accel_cross_axis;
  m.diagonal() += accel_scale_factor_error;
  return m;
}

std::vector<ImuCalibration> ImuCalibrationFile::Parse(const std::string& text,
                                                      const std::string& name) {
  return Reader(name).Parse(JsonKeyReader::ParseText(text, name));
}

std::vector<ImuCalibration> ImuCalibrationFile::Read(const std::string& path) {
  return Parse(JsonKeyReader::ReadFile(path), path);
}

bool ImuCalibrationFile::Write(const std::string& path,
                               const std::vector<ImuCalibration>& sensors) {
  // Hand-formatted so a matrix row stays on one line; numbers round-trip.
  std::ostringstream out;
  const auto vec = [&](const Eigen::Vector3d& v) {
    out << '[' << json(v.x()).dump() << ", " << json(v.y()).dump() << ", " << json(v.z()).dump()
        << ']';
  };
  // `column`: where the matrix's opening bracket is, to align the rows.
  const auto mat = [&](const Eigen::Matrix3d& m, int column) {
    out << '[';
    for (int r = 0; r < 3; ++r) {
      if (r > 0) out << ",\n" << std::string(static_cast<std::size_t>(column + 1), ' ');
      vec(m.row(r).transpose());
    }
    out << ']';
  };
  out << "{\n  \"format\": \"" << kFormatName << "\",\n  \"version\": 1,\n  \"sensors\": [";
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const ImuCalibration& c = sensors[i];
    out << (i > 0 ? "," : "") << "\n    {\"id\": " << json(c.id).dump() << ",\n";
    out << "     \"gyro\": {\"offset_dps\": ";
    vec(c.gyro_offset_radps * kRadToDeg);
    out << ",\n              \"scale_factor_error\": ";
    vec(c.gyro_scale_factor_error);
    out << ",\n              \"cross_axis\": ";
    mat(c.gyro_cross_axis, 28);
    out << '}';
    if (c.has_accel) {
      out << ",\n     \"accel\": {\"offset_mps2\": ";
      vec(c.accel_offset_mps2);
      out << ",\n               \"scale_factor_error\": ";
      vec(c.accel_scale_factor_error);
      out << ",\n               \"cross_axis\": ";
      mat(c.accel_cross_axis, 29);
      out << '}';
    }
    out << '}';
  }
  out << "\n  ]\n}\n";
  const std::string text = out.str();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  return std::fclose(f) == 0 && ok;
}

const ImuCalibration* ImuCalibrationFile::Find(const std::vector<ImuCalibration>& sensors,
                                               const std::string& id) {
  for (const auto& s : sensors)
    if (s.id == id) return &s;
  return nullptr;
}

}  // namespace dualheading::io
