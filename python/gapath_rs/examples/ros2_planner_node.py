"""A ROS 2 node that serves nav2's ``ComputePathToPose`` action with gapath_rs.

Not tested here: these machines have no ROS. It needs a sourced ROS 2 environment (Humble or later)
with ``nav2_msgs``, and ``pip install gapath_rs``. Run it beside nav2 (or alone, with a costmap
published on ``costmap_topic``)::

    python examples/ros2_planner_node.py --ros-args -p min_turn_radius:=0.5

It plans on the latest global costmap (nav2 publishes it as an ``OccupancyGrid``: 100 lethal, 99
inscribed, 1..98 the inflation band), with a point robot (the inscribed cells hold its radius) and
the band's width as the preferred clearance; the path comes back stamped from the plan's own
timing. The start is the request's ``start`` (``use_start``); without it, a node would look the
robot up in tf (left out here to keep the example short).
"""

import math

import numpy as np
import rclpy
from geometry_msgs.msg import PoseStamped
from nav2_msgs.action import ComputePathToPose
from nav_msgs.msg import OccupancyGrid, Path
from rclpy.action import ActionServer
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile

import gapath_rs
from gapath_rs import costmap, maps


class GapathPlanner(Node):
    def __init__(self) -> None:
        super().__init__("gapath_planner")
        self.declare_parameter("costmap_topic", "/global_costmap/costmap")
        self.declare_parameter("min_turn_radius", 0.0)
        self.declare_parameter("time_limit_s", 1.0)
        self.declare_parameter("method", "ours")
        self.workspace = None
        self.frame_id = "map"
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        topic = self.get_parameter("costmap_topic").value
        self.create_subscription(OccupancyGrid, topic, self.on_costmap, latched)
        self.server = ActionServer(self, ComputePathToPose, "compute_path_to_pose", self.on_goal)

    def on_costmap(self, msg: OccupancyGrid) -> None:
        q = msg.info.origin.orientation
        if abs(2 * math.atan2(q.z, q.w)) > 1e-9:
            self.get_logger().error("a rotated costmap is not supported")
            return
        values = np.asarray(msg.data, dtype=np.int8).reshape(msg.info.height, msg.info.width)
        grid = maps.from_costmap(
            costmap.from_grid_values(values),
            float(str(np.float32(msg.info.resolution))),  # the float32 as it was written
            (msg.info.origin.position.x, msg.info.origin.position.y),
            first_row="bottom",
        )
        self.workspace = gapath_rs.Workspace(grid)
        self.frame_id = msg.header.frame_id
        self.resolution = grid.resolution

    def on_goal(self, handle):
        result = ComputePathToPose.Result()
        req = handle.request
        if self.workspace is None or not req.use_start:
            handle.abort()
            return result
        s, g = req.start.pose.position, req.goal.pose.position
        options = {"time_limit_s": self.get_parameter("time_limit_s").value}
        radius = self.get_parameter("min_turn_radius").value
        if radius > 0:
            yaw = lambda o: 2 * math.atan2(o.z, o.w)  # noqa: E731
            options.update(
                min_turn_radius=radius,
                start_heading=yaw(req.start.pose.orientation),
                goal_heading=yaw(req.goal.pose.orientation),
            )
        r = self.workspace.plan(
            (s.x, s.y), (g.x, g.y), method=self.get_parameter("method").value, **options
        )
        if not r.feasible:
            handle.abort()
            return result
        now = self.get_clock().now()
        path = Path()
        path.header.frame_id = self.frame_id
        path.header.stamp = now.to_msg()
        for t, x, y, h in r.poses(step=self.resolution):
            ps = PoseStamped()
            ps.header.frame_id = self.frame_id
            ps.header.stamp = (now + Duration(seconds=float(t))).to_msg()
            ps.pose.position.x, ps.pose.position.y = float(x), float(y)
            ps.pose.orientation.z, ps.pose.orientation.w = math.sin(h / 2), math.cos(h / 2)
            path.poses.append(ps)
        result.path = path
        handle.succeed()
        return result


def main() -> None:
    rclpy.init()
    rclpy.spin(GapathPlanner())


if __name__ == "__main__":
    main()
