pub mod mpfb;
