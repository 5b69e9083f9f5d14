// SPDX-License-Identifier: Apache-2.0
// libFuzzer target for everything a client or a file can hand adom before any physics runs:
// scene JSON (files, `adom --scene`), CreateSessionRequest and SelectObjectRequest bytes (the
// server's requests), validated into core structs, observed, and selector parameters checked.
// Built by scripts/fuzz (clang, -DADOM_FUZZ=ON); any crash, leak or UB report is a bug.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "adom/io/proto.h"
#include "adom/observation.h"
#include "adom/scene_io.h"
#include "adom/selector_registry.h"
#include "adom/v1/pile_service.pb.h"

namespace {

// A valid scene is observed, and cheap selectors rank it: validation must have made it safe.
void exercise(const adom::Scene& scene) {
  if (scene.boxes.size() > 12) return;  // keep each input fast
  adom::ObserveOptions options;
  options.knowledge = adom::Knowledge::kPartial;
  if (const auto obs = adom::observe(scene, options))
    for (const char* name : {"cha", "kba"})
      (void)(*adom::default_registry().create(name))->rank(*obs, {});
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (auto scene = adom::scene_from_json(text)) exercise(*scene);

  adom::v1::CreateSessionRequest create;
  if (create.ParseFromArray(data, static_cast<int>(size)) && create.has_scene())
    if (auto scene = adom::io::validated_scene(create.scene())) exercise(*scene);

  adom::v1::SelectObjectRequest select;
  if (select.ParseFromArray(data, static_cast<int>(size))) {
    adom::ParamValues values(select.params().begin(), select.params().end());
    (void)adom::default_registry().create(select.selector(), values);
  }
  return 0;
}
