// loc2tool, tool2loc, flange, campos, campos-angles, fk.
#include <array>
#include <memory>
#include <sstream>

#include "command.hpp"
#include "headkit/headkit.hpp"

namespace headkit::cli {
namespace {

const std::vector<std::string> kEyes{"left", "right"};

Eye parse_eye(const std::string& name) { return name == "left" ? Eye::left : Eye::right; }

Eigen::Matrix4d matrix_from_row_major(const std::vector<double>& v) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = v[static_cast<std::size_t>(4 * r + c)];
  }
  return m;
}

std::string loc_text(const ValLocation& loc) {
  const auto v = loc.to_degrees();
  std::ostringstream s;
  s << "  X " << fixed(v[0], 3) << "  Y " << fixed(v[1], 3) << "  Z " << fixed(v[2], 3) << " mm\n"
    << "  O " << fixed(v[3], 4) << "  A " << fixed(v[4], 4) << "  T " << fixed(v[5], 4) << " deg\n";
  return s.str();
}

Json loc_json(const ValLocation& loc) {
  const auto v = loc.to_degrees();
  return Json{{"loc", Json(std::vector<double>(v.begin(), v.end()))}};
}

void emit_matrix(const Context& ctx, const std::string& title, const Eigen::Matrix4d& m) {
  ctx.emit(Json{{"matrix", matrix_json(m)}}, title + "\n" + matrix_text(m));
}

// X Y Z O A T as six named positionals, so a bad one is named in the error.
struct LocArgs {
  std::array<double, 6> v{};
  void add_to(CLI::App* cmd) {
    const char* names[6] = {"X", "Y", "Z", "O", "A", "T"};
    const char* help[6] = {"mm", "mm", "mm", "deg", "deg", "deg"};
    for (std::size_t i = 0; i < 6; ++i) cmd->add_option(names[i], v[i], help[i])->required();
  }
};

struct MatrixArgs {
  std::vector<double> m;
  void add_to(CLI::App* cmd) {
    cmd->add_option("m", m, "the 16 entries m00 m01 ... m33, row by row")->required()->expected(16);
  }
};

}  // namespace

void add_kinematics_commands(CLI::App& app, Context& ctx) {
  {
    auto args = std::make_shared<LocArgs>();
    auto* cmd = app.add_subcommand("loc2tool", "TOOL in LAB (4x4) from an absolute VAL location X Y Z O A T");
    args->add_to(cmd);
    cmd->callback([&ctx, args] {
      emit_matrix(ctx, "TOOL in LAB:", tool_in_lab(ValLocation::from_degrees(args->v)).matrix());
    });
  }
  {
    auto args = std::make_shared<MatrixArgs>();
    auto* cmd = app.add_subcommand("tool2loc", "VAL location X Y Z O A T of a TOOL-in-LAB matrix (16 numbers, row-major)");
    args->add_to(cmd);
    cmd->callback([&ctx, args] {
      const auto tool = Pose<Lab, Tool>::from_matrix(matrix_from_row_major(args->m), kTypedRotationTolerance);
      const ValLocation loc = location_of(tool);
      ctx.emit(loc_json(loc), "location:\n" + loc_text(loc));
    });
  }
  {
    auto args = std::make_shared<LocArgs>();
    auto* cmd = app.add_subcommand("flange", "FLANGE in LAB (4x4) from a TOOL location with TOOL = NULLTOOL");
    args->add_to(cmd);
    cmd->callback([&ctx, args] {
      emit_matrix(ctx, "FLANGE in LAB:", flange_in_lab(ValLocation::from_degrees(args->v), null_tool()).matrix());
    });
  }
  {
    struct Args {
      std::string eye;
      double alt_deg = 0, az_deg = 0;
    };
    auto args = std::make_shared<Args>();
    auto* cmd = app.add_subcommand("campos", "CamPos of one eye in FLANGE (4x4) from its altitude and azimuth");
    cmd->add_option("eye", args->eye, "left or right")->required()->check(CLI::IsMember(kEyes));
    cmd->add_option("ALT", args->alt_deg, "altitude, deg (positive looks up)")->required();
    cmd->add_option("AZ", args->az_deg, "azimuth, deg (positive looks right)")->required();
    cmd->callback([&ctx, args] {
      const RigidTransform t =
          cam_pos_transform(HeadGeometry{}, parse_eye(args->eye), deg_to_rad(args->alt_deg), deg_to_rad(args->az_deg));
      emit_matrix(ctx, "CamPos (" + args->eye + ") in FLANGE:", t.matrix());
    });
  }
  {
    struct Args {
      std::string eye;
      MatrixArgs matrix;
    };
    auto args = std::make_shared<Args>();
    auto* cmd = app.add_subcommand("campos-angles", "the (alt, az) that produce a CamPos (16 numbers, row-major)");
    cmd->add_option("eye", args->eye, "left or right")->required()->check(CLI::IsMember(kEyes));
    args->matrix.add_to(cmd);
    cmd->callback([&ctx, args] {
      const RigidTransform t = RigidTransform::from_matrix(matrix_from_row_major(args->matrix.m), kTypedRotationTolerance);
      const EyeAngles a =
          cam_pos_angles(HeadGeometry{}, parse_eye(args->eye), t, kTypedPositionTolerance_mm, kTypedRotationTolerance);
      ctx.emit(Json{{"alt", rad_to_deg(a.alt_rad)}, {"az", rad_to_deg(a.az_rad)}},
               "alt " + fixed(rad_to_deg(a.alt_rad)) + " deg  az " + fixed(rad_to_deg(a.az_rad)) + " deg\n");
    });
  }
  {
    auto joints = std::make_shared<std::array<double, 6>>();
    auto* cmd = app.add_subcommand("fk", "PUMA forward kinematics: TOOL location (NULLTOOL) from joint angles J1..J6");
    for (std::size_t i = 0; i < 6; ++i) {
      cmd->add_option("J" + std::to_string(i + 1), (*joints)[i], "deg")->required();
    }
    cmd->callback([&ctx, joints] {
      const ValLocation loc = location_from_joints(PumaParameters::puma760(), JointAngles::from_degrees(*joints));
      ctx.emit(loc_json(loc), "location:\n" + loc_text(loc));
    });
  }
}

}  // namespace headkit::cli
