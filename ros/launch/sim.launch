<!-- A complete demo: a scenario's simulated ALIP biped (clfnav_sim_node: the
     map, odom -> base_link tf and odometry of a legged robot) driven by
     clfnav_node in move_base's place, optionally with RViz. Send goals with
     RViz's "2D Nav Goal", ros/scripts/send_goal.py or any move_base client:

       roslaunch ros/launch/sim.launch scenario:=scenarios/indoor_cluttered_a.yaml rviz:=true
-->
<launch>
  <arg name="scenario" doc="a scenario YAML: the world, the biped and clfnav's parameters"/>
  <arg name="rviz" default="false"/>
  <arg name="scenario_path" value="$(eval arg('scenario') if arg('scenario').startswith('/') else optenv('PWD', '.') + '/' + arg('scenario'))"/>

  <node pkg="clfnav" type="clfnav_sim_node" name="clfnav_sim" output="screen" required="true">
    <param name="scenario" value="$(arg scenario_path)"/>
  </node>
  <include file="$(dirname)/clfnav.launch">
    <arg name="scenario" value="$(arg scenario_path)"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(dirname)/../rviz/clfnav.rviz"/>
</launch>
