#include <gtest/gtest.h>

#include "adom/scene_io.h"

TEST(SceneIo, Placeholder) { EXPECT_TRUE(true); }
