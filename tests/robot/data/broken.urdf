<?xml version="1.0"?>
<!-- deliberately broken: a joint refers to a link that does not exist -->
<robot name="broken">
  <link name="a"/>
  <joint name="j" type="revolute">
    <parent link="a"/>
    <child link="missing"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
</robot>
