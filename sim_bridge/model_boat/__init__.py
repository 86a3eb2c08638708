"""The model boat of Table 2.3: two propellers, two rudders, a 3-DoF hull plant."""
