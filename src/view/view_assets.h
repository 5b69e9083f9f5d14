// SPDX-License-Identifier: Apache-2.0
#pragma once
// The page's assets, embedded by the build (src/view/embed_assets.cmake): the template and the
// three.js modules from npm (src/view/package.json; scripts/setup runs npm ci).

namespace adom::view {

extern const char* const kPageTemplate;
extern const char* const kThreeModule;    // three/build/three.module.min.js
extern const char* const kOrbitControls;  // three/examples/jsm/controls/OrbitControls.js

}  // namespace adom::view
