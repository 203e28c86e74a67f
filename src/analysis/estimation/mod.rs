//! Estimation from time records: spectra (Welch), and FRFs with coherence (H1) measured from a simulated
//! or recorded response, as a laboratory would measure a body on a shaker.

pub mod measured_frf;
pub mod spectral;
