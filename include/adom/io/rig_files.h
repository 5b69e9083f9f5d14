// SPDX-License-Identifier: Apache-2.0
#pragma once
// The rig's files as protobuf JSON of proto/adom/v1/rig.proto, parsed and validated once here.

#include <string>

#include "adom/camera.h"
#include "adom/markers.h"
#include "adom/perception.h"
#include "adom/result.h"
#include "adom/v1/rig.pb.h"

namespace adom::io {

struct CameraFile {
  CameraModel camera;
  double depth_scale = 5000.0;  // depth PNG units per metre
};

Result<CameraFile> from_proto(const v1::CameraInfo& msg);
v1::CameraInfo to_proto(const CameraModel& camera, double depth_scale = 5000.0);
Result<DimensionTable> from_proto(const v1::DimensionTable& msg);
v1::DimensionTable to_proto(const DimensionTable& table);

Result<CameraFile> load_camera_file(const std::string& path);
Result<DimensionTable> load_dimension_table(const std::string& path);

/// "#rrggbb" and back.
std::string colour_text(const Rgb& colour);
Result<Rgb> colour_from_text(const std::string& text);

}  // namespace adom::io
