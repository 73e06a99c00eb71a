// fixate, project, stereo.
#include <memory>
#include <sstream>

#include "command.hpp"
#include "headkit/headkit.hpp"

namespace headkit::cli {

void add_vision_commands(CLI::App& app, Context& ctx) {
  {
    auto p = std::make_shared<std::array<double, 3>>();
    auto* cmd = app.add_subcommand("fixate", "head angles (alt, az_left, az_right) that fixate a FLANGE point X Y Z");
    cmd->add_option("X", (*p)[0], "mm")->required();
    cmd->add_option("Y", (*p)[1], "mm")->required();
    cmd->add_option("Z", (*p)[2], "mm")->required();
    cmd->callback([&ctx, p] {
      const HeadAngles a = fixate(HeadGeometry{}, Point<Flange>((*p)[0], (*p)[1], (*p)[2]));
      ctx.emit(Json{{"alt", rad_to_deg(a.alt_rad)},
                    {"az_left", rad_to_deg(a.az_left_rad)},
                    {"az_right", rad_to_deg(a.az_right_rad)}},
               "alt " + fixed(rad_to_deg(a.alt_rad)) + "  az_left " + fixed(rad_to_deg(a.az_left_rad)) + "  az_right " +
                   fixed(rad_to_deg(a.az_right_rad)) + " deg\n");
    });
  }
  {
    struct Args {
      std::string eye;
      double alt_deg = 0, az_deg = 0;
      std::array<double, 3> p{};
    };
    auto args = std::make_shared<Args>();
    auto* cmd = app.add_subcommand("project", "pixel (x_hat, y_hat) of a FLANGE point in one eye at (ALT, AZ)");
    cmd->add_option("eye", args->eye, "left or right")->required()->check(CLI::IsMember({"left", "right"}));
    cmd->add_option("ALT", args->alt_deg, "deg")->required();
    cmd->add_option("AZ", args->az_deg, "deg")->required();
    cmd->add_option("X", args->p[0], "mm")->required();
    cmd->add_option("Y", args->p[1], "mm")->required();
    cmd->add_option("Z", args->p[2], "mm")->required();
    cmd->callback([&ctx, args] {
      const Eye eye = args->eye == "left" ? Eye::left : Eye::right;
      const RigidTransform cam = cam_pos_transform(HeadGeometry{}, eye, deg_to_rad(args->alt_deg), deg_to_rad(args->az_deg));
      const Pixel px = Intrinsics{}.project(cam.inverse().apply(Eigen::Vector3d(args->p[0], args->p[1], args->p[2])));
      ctx.emit(Json{{"pixel", {px.x(), px.y()}}}, "x_hat " + fixed(px.x()) + "  y_hat " + fixed(px.y()) + " px\n");
    });
  }
  {
    struct Args {
      double alt_deg = 0, az_left_deg = 0, az_right_deg = 0;
      double xl = 0, yl = 0, xr = 0, yr = 0;
      std::string method = "optimal";
      double sigma_px = 1.0;
    };
    auto args = std::make_shared<Args>();
    auto* cmd = app.add_subcommand("stereo", "triangulate a FLANGE point from its pixels in both eyes");
    cmd->add_option("ALT", args->alt_deg, "deg")->required();
    cmd->add_option("AZ_L", args->az_left_deg, "deg")->required();
    cmd->add_option("AZ_R", args->az_right_deg, "deg")->required();
    cmd->add_option("XL", args->xl, "left x_hat, px")->required();
    cmd->add_option("YL", args->yl, "left y_hat, px")->required();
    cmd->add_option("XR", args->xr, "right x_hat, px")->required();
    cmd->add_option("YR", args->yr, "right y_hat, px")->required();
    cmd->add_option("--method", args->method, "pinv, midpoint or optimal (default optimal)")
        ->check(CLI::IsMember({"pinv", "pseudoinverse", "midpoint", "optimal"}));
    cmd->add_option("--sigma", args->sigma_px, "pixel noise, px, for the covariance (default 1)")
        ->check(CLI::PositiveNumber);
    cmd->callback([&ctx, args] {
      const StereoMethod method = parse_stereo_method(args->method);
      const StereoRig rig(HeadGeometry{}, HeadAngles::from_degrees(args->alt_deg, args->az_left_deg, args->az_right_deg));
      StereoOptions options;
      options.pixel_sigma_px = args->sigma_px;
      const StereoPoint s = rig.triangulate(method, {args->xl, args->yl}, {args->xr, args->yr}, options);
      if (!s.ok()) throw InvalidArgument(std::string("cannot triangulate: ") + stereo_status_name(s.status));
      const Json doc{{"point", vector_json(Eigen::VectorXd(s.point.vector()))},
                     {"method", stereo_method_name(method)},
                     {"residual", {{"ray_gap_mm", s.ray_gap_mm}, {"reprojection_rms_px", s.reprojection_rms_px}}},
                     {"covariance_mm2", matrix_json(Eigen::MatrixXd(s.covariance_mm2))},
                     {"pixel_sigma_px", args->sigma_px}};
      std::ostringstream text;
      text << "FLANGE point  " << fixed(s.point.x(), 3) << "  " << fixed(s.point.y(), 3) << "  " << fixed(s.point.z(), 3)
           << " mm  (" << stereo_method_name(method) << ")\n"
           << "ray gap " << fixed(s.ray_gap_mm, 4) << " mm   reprojection rms " << fixed(s.reprojection_rms_px, 4)
           << " px\n"
           << "sd at " << args->sigma_px << " px  " << fixed(std::sqrt(s.covariance_mm2(0, 0)), 3) << "  "
           << fixed(std::sqrt(s.covariance_mm2(1, 1)), 3) << "  " << fixed(std::sqrt(s.covariance_mm2(2, 2)), 3)
           << " mm\n";
      ctx.emit(doc, text.str());
    });
  }
}

}  // namespace headkit::cli
