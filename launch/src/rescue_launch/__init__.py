"""rescue_launch's Python side: the bring-up check (bringup)."""
