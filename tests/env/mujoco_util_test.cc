// Tests of the MuJoCo plumbing: model loading from text, error handler, id look-ups, MJCF
// composition.
#include "cfgail/env/mujoco_util.h"

#include <gtest/gtest.h>

#include "cfgail/core/error.h"
#include "cfgail/env/fetch_model.h"
#include "env_test_util.h"

namespace cfgail::env {
namespace {

using MujocoUtilTest = MujocoTest;

TEST_F(MujocoUtilTest, LoadsModelFromText) {
  const ModelPtr model = LoadModelFromString(
      "<mujoco><worldbody><body name='b'><freejoint/><geom size='0.1'/></body></worldbody>"
      "</mujoco>",
      "tiny.xml");
  EXPECT_EQ(model->nbody, 2);
  EXPECT_EQ(RequireId(model.get(), mjOBJ_BODY, "b"), 1);
}

TEST_F(MujocoUtilTest, BadXmlThrowsWithCompilerMessage) {
  try {
    LoadModelFromString("<mujoco><worldbody><joint range='0 1'/></worldbody></mujoco>", "bad.xml");
    FAIL() << "expected Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.xml"), std::string::npos) << e.what();
  }
}

TEST_F(MujocoUtilTest, MissingNameThrows) {
  const ModelPtr model = LoadFetchModel(FetchTaskByName("FetchReach"));
  EXPECT_THROW(RequireId(model.get(), mjOBJ_SITE, "object0"), Error);  // Reach has no object
}

TEST_F(MujocoUtilTest, MujocoErrorThrows) {
  InstallMujocoHandlers();
  try {
    mju_error("deliberate");
    FAIL() << "expected Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("deliberate"), std::string::npos) << e.what();
  }
}

TEST_F(MujocoUtilTest, ComposedXmlHasNoMarkersLeft) {
  for (const std::string& name : EnvNames()) {
    const std::string xml = FetchModelXml(FetchTaskByName(name));
    EXPECT_EQ(xml.find("@ROBOT@"), std::string::npos) << name;
    EXPECT_EQ(xml.find("@OBJECT@"), std::string::npos) << name;
    EXPECT_EQ(xml.find("@FLOOR_POS@"), std::string::npos) << name;
    EXPECT_EQ(xml.find("<mesh"), std::string::npos) << name;  // primitives only
  }
}

}  // namespace
}  // namespace cfgail::env
