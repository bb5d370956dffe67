// ymm FMA peak per core (docs/engine.md §9): 12 independent chains of vfmadd (4 doubles each), N iterations per thread.
// gcc -O2 -mavx2 -mfma -pthread docs/fma_peak.c -o build/fma_peak && build/fma_peak 1 && build/fma_peak 2
#include <immintrin.h>
#include <stdio.h>
#include <time.h>
#include <stdlib.h>
#include <pthread.h>
static double secs(void){struct timespec t;clock_gettime(CLOCK_MONOTONIC,&t);return t.tv_sec+1e-9*t.tv_nsec;}
static long N=200000000;
static double sink[64];
void* work(void* arg){
  int id=(int)(long)arg;
  __m256d a=_mm256_set1_pd(0.999999), b=_mm256_set1_pd(1e-9);
  double q=id+1.0; __m256d x0=_mm256_set1_pd(q),x1=_mm256_set1_pd(q+.1),x2=_mm256_set1_pd(q+.2),x3=_mm256_set1_pd(q+.3),x4=_mm256_set1_pd(q+.4),x5=_mm256_set1_pd(q+.5),x6=_mm256_set1_pd(q+.6),x7=_mm256_set1_pd(q+.7),x8=_mm256_set1_pd(q+.8),x9=_mm256_set1_pd(q+.9),x10=_mm256_set1_pd(q+1.1),x11=_mm256_set1_pd(q+1.2);
  for(long i=0;i<N;i++){
    x0=_mm256_fmadd_pd(x0,a,b);x1=_mm256_fmadd_pd(x1,a,b);x2=_mm256_fmadd_pd(x2,a,b);x3=_mm256_fmadd_pd(x3,a,b);
    x4=_mm256_fmadd_pd(x4,a,b);x5=_mm256_fmadd_pd(x5,a,b);x6=_mm256_fmadd_pd(x6,a,b);x7=_mm256_fmadd_pd(x7,a,b);
    x8=_mm256_fmadd_pd(x8,a,b);x9=_mm256_fmadd_pd(x9,a,b);x10=_mm256_fmadd_pd(x10,a,b);x11=_mm256_fmadd_pd(x11,a,b);
  }
  __m256d s=_mm256_add_pd(_mm256_add_pd(_mm256_add_pd(x0,x1),_mm256_add_pd(x2,x3)),_mm256_add_pd(_mm256_add_pd(x4,x5),_mm256_add_pd(x6,x7)));
  s=_mm256_add_pd(s,_mm256_add_pd(_mm256_add_pd(x8,x9),_mm256_add_pd(x10,x11)));
  double o[4]; _mm256_storeu_pd(o,s); sink[id]=o[0]+o[1]+o[2]+o[3];
  return 0;
}
int main(int argc,char**argv){
  int T=argc>1?atoi(argv[1]):1; if(argc>2) N=atol(argv[2]);
  pthread_t th[8]; double t0=secs();
  for(int i=0;i<T;i++) pthread_create(&th[i],0,work,(void*)(long)i);
  for(int i=0;i<T;i++) pthread_join(th[i],0);
  double dt=secs()-t0; double fl=(double)T*N*12*4*2;
  printf("threads %d  %.3f s  %.1f GF/s  (sink %g)\n",T,dt,fl/dt/1e9,sink[0]);
}
