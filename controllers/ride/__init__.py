"""Ride control: skyhook, groundhook and hybrid damping (active, continuous and on/off
semi-active), and the H2 active suspension by LQR on the road-velocity model
(:func:`linear_models.road_noise.quarter_car_road_velocity`) closed as state feedback.
"""
