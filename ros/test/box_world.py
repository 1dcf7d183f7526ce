"""What the two rospy test robots share (sim_robot.py, move_base_sim.py): an
8 x 6 m map at 5 cm with a box in the middle, and an omnidirectional robot
that integrates body-frame commands."""
import math

from nav_msgs.msg import OccupancyGrid

RES, W, H = 0.05, 160, 120
BOX = (3.6, 4.4, 2.2, 3.8)  # x0, x1, y0, y1
FOOTPRINT = 0.2  # robot.footprint_radius


def box_distance(x, y):
    """Distance from (x, y) to the box (0 inside)."""
    dx = max(BOX[0] - x, 0.0, x - BOX[1])
    dy = max(BOX[2] - y, 0.0, y - BOX[3])
    return math.hypot(dx, dy)


def occupancy_grid():
    """The map: 100 on the box's cells, 0 elsewhere, in frame map."""
    grid = OccupancyGrid()
    grid.header.frame_id = "map"
    grid.info.resolution = RES
    grid.info.width, grid.info.height = W, H
    grid.info.origin.orientation.w = 1.0
    grid.data = [100 if box_distance((i % W + 0.5) * RES, (i // W + 0.5) * RES) == 0.0 else 0
                 for i in range(W * H)]
    return grid


def integrate(state, dt):
    """Advances state {"x", "y", "yaw", "cmd": (vx, vy, wz)} by dt with its body-frame command."""
    vx, vy, w = state["cmd"]
    c, s = math.cos(state["yaw"]), math.sin(state["yaw"])
    state["x"] += (c * vx - s * vy) * dt
    state["y"] += (s * vx + c * vy) * dt
    state["yaw"] += w * dt
