# module env: the GoalEnv interface and the four Fetch tasks on MuJoCo; never links LibTorch.
cfgail_embed(kCfgailFetchSceneXml ${CMAKE_CURRENT_SOURCE_DIR}/assets/fetch_scene.xml
             ${CMAKE_CURRENT_BINARY_DIR}/fetch_scene_xml.cc)
cfgail_embed(kCfgailFetchRobotXml ${CMAKE_CURRENT_SOURCE_DIR}/assets/fetch_robot.xml
             ${CMAKE_CURRENT_BINARY_DIR}/fetch_robot_xml.cc)
cfgail_library(cfgail_env
  SOURCES goal_env.cc fetch_task.cc fetch_model.cc fetch_env.cc mujoco_util.cc
          ${CMAKE_CURRENT_BINARY_DIR}/fetch_scene_xml.cc
          ${CMAKE_CURRENT_BINARY_DIR}/fetch_robot_xml.cc
  DEPS cfgail_core mujoco::mujoco)
