// The smallest scene ReadSceneConfig and World accept: one planar SimBot with its drive and
// eye, one planar puck next to the source, the nest and source markers, four walls. Shared by
// the tests that feed the scene reader bad input through the library and through `forager run`.
#ifndef FORAGER_TESTS_COMMON_MINI_SCENE_H_
#define FORAGER_TESTS_COMMON_MINI_SCENE_H_

#include <string>

namespace forager::testing {

// `custom` goes into <custom> as it is; without `with_drive` the robot lacks its drive (the
// custom numeric simbot_0_drive, forager/drive.h).
inline std::string MiniScene(const std::string& custom, bool with_drive = true) {
  const std::string drive =
      with_drive ? R"(<numeric name="simbot_0_drive" data="20 0.05 2 0.08 0.3 7.5"/>)" : "";
  return R"(<mujoco model="mini">
  <custom>
    )" + custom + R"(
    )" + drive + R"(
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <geom name="wall_east" type="box" size="0.02 1 0.05" pos="1.02 0 0.05"/>
    <geom name="wall_west" type="box" size="0.02 1 0.05" pos="-1.02 0 0.05"/>
    <geom name="wall_north" type="box" size="1 0.02 0.05" pos="0 1.02 0.05"/>
    <geom name="wall_south" type="box" size="1 0.02 0.05" pos="0 -1.02 0.05"/>
    <geom name="nest_marker" type="box" size="0.025 0.025 0.001" pos="-0.5 0 0.001"/>
    <geom name="source_marker" type="box" size="0.025 0.025 0.001" pos="0.5 0 0.001"/>
    <body name="simbot_0" pos="0 0 0.02">
      <joint name="simbot_0_x" type="slide" axis="1 0 0"/>
      <joint name="simbot_0_y" type="slide" axis="0 1 0"/>
      <joint name="simbot_0_yaw" type="hinge" axis="0 0 1"/>
      <geom name="simbot_0_chassis" type="box" size="0.05 0.05 0.015" mass="0.2"/>
      <site name="simbot_0_eye" pos="0 0 0.03"/>
      <site name="simbot_0_left_wheel_contact" pos="0 0.04 0"/>
      <site name="simbot_0_right_wheel_contact" pos="0 -0.04 0"/>
    </body>
    <body name="puck_00" pos="0.6 0 0.01">
      <joint name="puck_00_x" type="slide" axis="1 0 0"/>
      <joint name="puck_00_y" type="slide" axis="0 1 0"/>
      <joint name="puck_00_yaw" type="hinge" axis="0 0 1"/>
      <geom name="puck_00" type="cylinder" size="0.02 0.01"/>
    </body>
  </worldbody>
</mujoco>
)";
}

}  // namespace forager::testing

#endif  // FORAGER_TESTS_COMMON_MINI_SCENE_H_
