// fixate, project, stereo.
#include <memory>
#include <sstream>
#include <vector>

#include "command.hpp"
#include "headkit/headkit.hpp"

namespace headkit::cli {

void add_vision_commands(CLI::App& app, Context& ctx) {
  {
    struct Args {
      std::array<double, 3> p{};
      bool fixed = false, lab = false;
      std::vector<double> loc;
    };
    auto args = std::make_shared<Args>();
    auto* cmd = app.add_subcommand("fixate",
                                   "head angles (alt, az_left, az_right) that fixate a FLANGE point X Y Z; with "
                                   "--port/--sim/--qemu the head moves there and each eye's error is reported");
    cmd->add_option("X", args->p[0], "mm")->required();
    cmd->add_option("Y", args->p[1], "mm")->required();
    cmd->add_option("Z", args->p[2], "mm")->required();
    cmd->add_flag("--fixed", args->fixed,
                  "also run the firmware's fixed-point code and print both, their difference, and how far the "
                  "fixed angles put the point from each image centre");
    cmd->add_flag("--lab", args->lab, "X Y Z is a LAB point, seen from the robot's location (--loc)");
    cmd->add_option("--loc", args->loc, "the robot's TOOL location X Y Z O A T (mm, deg; default INIT)")
        ->expected(6);
    cmd->callback([&ctx, args] {
      if (!args->loc.empty() && !args->lab) throw InvalidArgument("--loc goes with --lab");
      if (args->lab) {
        // The simulated arm at the given location (TOOL = NULLTOOL), the point into FLANGE.
        RobotConfig robot;
        if (!args->loc.empty()) {
          robot.move_to(ValLocation::from_degrees({args->loc[0], args->loc[1], args->loc[2], args->loc[3],
                                                   args->loc[4], args->loc[5]}));
        }
        const Point<Flange> f = robot.lab_in_flange() * Point<Lab>(args->p[0], args->p[1], args->p[2]);
        args->p = {f.x(), f.y(), f.z()};
      }
      if (ctx.device()) {
        fixate_with_head(ctx, args->p);
        return;
      }
      const HeadGeometry head;
      const Point<Flange> target(args->p[0], args->p[1], args->p[2]);
      const HeadAngles a = fixate(head, target);
      auto angles_json = [](const HeadAngles& h) {
        return Json{{"alt", rad_to_deg(h.alt_rad)}, {"az_left", rad_to_deg(h.az_left_rad)},
                    {"az_right", rad_to_deg(h.az_right_rad)}};
      };
      auto angles_text = [](const char* label, const HeadAngles& h, int decimals) {
        return std::string(label) + "alt " + fixed(rad_to_deg(h.alt_rad), decimals) + "  az_left " +
               fixed(rad_to_deg(h.az_left_rad), decimals) + "  az_right " + fixed(rad_to_deg(h.az_right_rad), decimals) +
               " deg\n";
      };
      Json doc = angles_json(a);
      if (!args->fixed) {
        ctx.emit(doc, angles_text("", a, 4));
        return;
      }
      // The firmware sees the point in Q15.16 mm; reproject its answer in double.
      const HeadAngles f = fixate_fixed(head, target);
      const Point<Flange> seen = from_fixed(to_fixed(target));
      const Intrinsics camera;
      const Pixel left = project(camera, cam_pos<Eye::left>(head, f), seen);
      const Pixel right = project(camera, cam_pos<Eye::right>(head, f), seen);
      const HeadAngles diff{f.alt_rad - a.alt_rad, f.az_left_rad - a.az_left_rad, f.az_right_rad - a.az_right_rad};
      const double left_px = (left - Pixel(camera.centre_x_px, camera.centre_y_px)).norm();
      const double right_px = (right - Pixel(camera.centre_x_px, camera.centre_y_px)).norm();
      doc["fixed"] = angles_json(f);
      doc["difference_deg"] = angles_json(diff);
      doc["fixed_reprojection_px"] = {{"left", left_px}, {"right", right_px}};
      std::ostringstream text;
      text << angles_text("double  ", a, 9) << angles_text("fixed   ", f, 9) << angles_text("diff    ", diff, 9)
           << "fixed angles put the point " << left_px << " px (left) and " << right_px
           << " px (right) from the image centres\n";
      ctx.emit(doc, text.str());
    });
  }
  {
    struct Args {
      std::string eye;
      double alt_deg = 0, az_deg = 0;
      std::array<double, 3> p{};
      bool fixed = false;
    };
    auto args = std::make_shared<Args>();
    auto* cmd = app.add_subcommand("project", "pixel (x_hat, y_hat) of a FLANGE point in one eye at (ALT, AZ)");
    cmd->add_flag("--fixed", args->fixed, "also run the firmware's fixed-point projection; print both and the difference");
    cmd->add_option("eye", args->eye, "left or right")->required()->check(CLI::IsMember({"left", "right"}));
    cmd->add_option("ALT", args->alt_deg, "deg")->required();
    cmd->add_option("AZ", args->az_deg, "deg")->required();
    cmd->add_option("X", args->p[0], "mm")->required();
    cmd->add_option("Y", args->p[1], "mm")->required();
    cmd->add_option("Z", args->p[2], "mm")->required();
    cmd->callback([&ctx, args] {
      const Eye eye = args->eye == "left" ? Eye::left : Eye::right;
      const RigidTransform cam = cam_pos_transform(HeadGeometry{}, eye, deg_to_rad(args->alt_deg), deg_to_rad(args->az_deg));
      const Point<Flange> point(args->p[0], args->p[1], args->p[2]);
      const Pixel px = Intrinsics{}.project(cam.inverse().apply(point.vector()));
      if (!args->fixed) {
        ctx.emit(Json{{"pixel", {px.x(), px.y()}}}, "x_hat " + fixed(px.x()) + "  y_hat " + fixed(px.y()) + " px\n");
        return;
      }
      const Pixel fp = project_fixed(HeadGeometry{}, Intrinsics{}, eye, deg_to_rad(args->alt_deg),
                                     deg_to_rad(args->az_deg), point);
      ctx.emit(Json{{"pixel", {px.x(), px.y()}},
                    {"fixed", {{"pixel", {fp.x(), fp.y()}}}},
                    {"difference_px", {fp.x() - px.x(), fp.y() - px.y()}}},
               "double  x_hat " + fixed(px.x(), 6) + "  y_hat " + fixed(px.y(), 6) + " px\nfixed   x_hat " +
                   fixed(fp.x(), 6) + "  y_hat " + fixed(fp.y(), 6) + " px\ndiff    " + fixed(fp.x() - px.x(), 6) +
                   "  " + fixed(fp.y() - px.y(), 6) + " px\n");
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
