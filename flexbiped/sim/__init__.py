"""Runs scenarios in MuJoCo at the control period; sensor models; ground truth for logs only."""
