"""The topics of a recorded flight (issue 21): what record_flight records and flight_report reads.
Names follow the launch files' defaults; mavros_ns and dynamixel_ns move the lab's topics."""


def flight_topics(mavros_ns="/mavros", dynamixel_ns="/dynamixel_workbench"):
    """{role: topic} of every topic a flight report needs or a later audit wants."""
    return {
        # the robot
        "odom": mavros_ns + "/local_position/odom",
        "joints": dynamixel_ns + "/joint_states",
        "fcu_state": mavros_ns + "/state",
        # goals and outcomes
        "action_goal": "/planning/execute_ee_goal/goal",
        "action_result": "/planning/execute_ee_goal/result",
        "action_feedback": "/planning/execute_ee_goal/feedback",
        "ee_goal": "/planning/ee_goal",
        "ee_goal_full": "/planning/ee_goal_full",
        "result": "/planning/result",
        # trajectories and setpoints
        "trajectory": "/planning/trajectory",
        "committed": "/planning/committed",
        "setpoint_raw": mavros_ns + "/setpoint_raw/local",
        "setpoint_position": mavros_ns + "/setpoint_position/local",
        "joint_trajectory": dynamixel_ns + "/joint_trajectory",
        "bridge_status": "/bridge/status",
        "active_plan": "/bridge/active_plan",
        "refused_count": "/bridge/refused_count",
        # the map and its updates
        "boxes": "/mapping/boxes",
        "cells": "/mapping/occupied_cells",
        "map_snapshot": "/mapping/map_snapshot",
        "sensor_status": "/mapping/sensor_status",
        # live tuning
        "planning_tuning": "/planning/tuning_status",
        "bridge_tuning": "/bridge/tuning_status",
        "envelope": "/bridge/envelope",
    }
