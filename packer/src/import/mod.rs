pub mod bvh;
pub mod mpfb;
pub mod pose;
