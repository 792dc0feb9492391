pub mod bvh;
pub mod mpfb;
pub mod pose;
pub mod pose_solve;
