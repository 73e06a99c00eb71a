// SPDX-License-Identifier: MIT
// The host's own head geometry and camera, as the CLI knows them: the report's defaults,
// or the file `--geometry FILE` names. The file is a JSON object of the configuration's
// geometry and camera keys under their shown names (degrees for angles, as `config
// export` writes them: "geometry.left_offset_mm", "geometry.max_alt_deg",
// "camera.focal_px"); a key it leaves out keeps the report's value; a key of another
// group, an unknown key or a bad value is an error naming it. One camera for both eyes
// (the head holds one).
#pragma once

#include "command.hpp"
#include "headkit/robot_state.hpp"

namespace headkit::cli {

// InvalidArgument naming the file and the key for a file it cannot take.
HeadConfig host_geometry(const Context& ctx);

}  // namespace headkit::cli
