//! FABRIK for the arm (shoulder → elbow → wrist) with a pole vector and an elbow limit.
