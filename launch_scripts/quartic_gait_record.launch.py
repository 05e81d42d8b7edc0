"""Starts quartic_gait_node and records all its topics with `ros2 bag record` (MCAP).

    ros2 launch quartic_gait quartic_gait_record.launch.py [bag:=DIR] [params_file:=FILE] [namespace:=NS]

Our message types (quartic_gait/msg/GaitState, GaitEvent) need the colcon-built package
sourced so that rosbag2 has their type support.
"""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, ExecuteProcess, IncludeLaunchDescription, OpaqueFunction
from launch.launch_description_sources import PythonLaunchDescriptionSource
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution
from launch_ros.substitutions import FindPackageShare

TOPICS = ["leg_force", "com_odom", "gait_state", "gait_events", "cmd_vel", "cmd_amplitude"]
GLOBAL_TOPICS = ["/diagnostics", "/tf", "/rosout"]


def _record(context):
    ns = LaunchConfiguration("namespace").perform(context).strip("/")
    prefix = f"/{ns}/" if ns else "/"
    topics = [prefix + t for t in TOPICS] + GLOBAL_TOPICS
    bag = LaunchConfiguration("bag").perform(context)
    cmd = ["ros2", "bag", "record", "-s", "mcap"] + (["-o", bag] if bag else []) + topics
    return [ExecuteProcess(cmd=cmd, output="screen")]


def generate_launch_description():
    node = IncludeLaunchDescription(
        PythonLaunchDescriptionSource(
            PathJoinSubstitution([FindPackageShare("quartic_gait"), "launch_scripts", "quartic_gait.launch.py"])
        ),
        launch_arguments={
            "params_file": LaunchConfiguration("params_file"),
            "namespace": LaunchConfiguration("namespace"),
        }.items(),
    )
    default_params = PathJoinSubstitution(
        [FindPackageShare("quartic_gait"), "launch_scripts", "quartic_gait_node.yaml"]
    )
    return LaunchDescription(
        [
            DeclareLaunchArgument("params_file", default_value=default_params),
            DeclareLaunchArgument("namespace", default_value=""),
            DeclareLaunchArgument("bag", default_value="", description="output bag directory (default: rosbag2_<date>)"),
            node,
            OpaqueFunction(function=_record),
        ]
    )
