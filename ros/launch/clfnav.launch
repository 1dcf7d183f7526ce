<!-- clfnav in move_base's place: clfnav_node under the name move_base, so that
     the action (move_base), move_base_simple/goal and the ~topics are where
     move_base users look for them. Scenario paths are absolute or taken from
     the folder roslaunch runs in. See docs/ros.md. -->
<launch>
  <arg name="scenario" default="" doc="a scenario YAML whose values become the defaults"/>
  <arg name="params" default="" doc="a YAML file of ~section/key and node parameters (rosparam load)"/>
  <arg name="global_frame" default="map"/>
  <arg name="robot_base_frame" default="base_link"/>
  <arg name="pose_source" default="tf" doc="tf, odom or pose"/>
  <arg name="node_name" default="move_base"/>
  <arg name="scenario_path" value="$(eval arg('scenario') if arg('scenario') == '' or arg('scenario').startswith('/') else optenv('PWD', '.') + '/' + arg('scenario'))"/>
  <arg name="params_path" value="$(eval arg('params') if arg('params') == '' or arg('params').startswith('/') else optenv('PWD', '.') + '/' + arg('params'))"/>

  <node pkg="clfnav" type="clfnav_node" name="$(arg node_name)" output="screen" required="true">
    <param name="scenario" value="$(arg scenario_path)"/>
    <param name="global_frame" value="$(arg global_frame)"/>
    <param name="robot_base_frame" value="$(arg robot_base_frame)"/>
    <param name="pose_source" value="$(arg pose_source)"/>
    <rosparam if="$(eval arg('params') != '')" command="load" file="$(arg params_path)"/>
  </node>
</launch>
