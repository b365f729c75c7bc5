/* The bare reference kernel of benches/model.rs: x <- G x, G 16 x 16 column-major, `steps`
   times, compiled with plain -O2 (no -march: baseline x86-64, as the FMU is). */
void gearbox_bench_matvec16(const double *g, double *x, long steps) {
    double y[16];
    for (long s = 0; s < steps; s++) {
        for (int i = 0; i < 16; i++) y[i] = 0.0;
        for (int j = 0; j < 16; j++) {
            double xj = x[j];
            for (int i = 0; i < 16; i++) y[i] += g[j * 16 + i] * xj;
        }
        for (int i = 0; i < 16; i++) x[i] = y[i];
    }
}
