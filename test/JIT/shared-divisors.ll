; RUN: %opt -passes='shaderjit-shared-divisors<short-blocks>' -S %s | FileCheck %s
; RUN: %opt -passes=shaderjit-shared-divisors -S %s | FileCheck %s --check-prefix=LONG

; SharedDivisors.cpp: divisions of several numerators by one divisor divide
; 1 by it once and refine each quotient with fused multiply-adds; any lane
; outside the refinement's range takes the divisions as written. A
; numerator computed after the first division, a lone division, and a
; function whose target has no FMA keep their divisions. By default, short
; blocks like these keep them too.

; LONG-NOT: @llvm.fma

; CHECK-LABEL: define <8 x double> @normalize(
; CHECK: entry:
; CHECK: %recip = fdiv <8 x double> {{<double 1.000000e\+00.*>|splat \(double 1.000000e\+00\)}}, %len
; CHECK: [[DBITS:%.*]] = bitcast <8 x double> %len to <8 x i64>
; CHECK: [[DMAG:%.*]] = and <8 x i64> [[DBITS]],
; CHECK: [[DOFF:%.*]] = sub <8 x i64> [[DMAG]],
; CHECK: icmp ule <8 x i64> [[DOFF]],
; CHECK: [[Q0:%.*]] = fmul <8 x double> %x, %recip
; CHECK: [[NQ0:%.*]] = fneg <8 x double> [[Q0]]
; CHECK: [[R0:%.*]] = call <8 x double> @llvm.fma.v8f64(<8 x double> [[NQ0]], <8 x double> %len, <8 x double> %x)
; CHECK: [[Q1:%.*]] = call <8 x double> @llvm.fma.v8f64(<8 x double> [[R0]], <8 x double> %recip, <8 x double> [[Q0]])
; CHECK: [[NQ1:%.*]] = fneg <8 x double> [[Q1]]
; CHECK: [[R1:%.*]] = call <8 x double> @llvm.fma.v8f64(<8 x double> [[NQ1]], <8 x double> %len, <8 x double> %x)
; CHECK: [[Q:%.*]] = call <8 x double> @llvm.fma.v8f64(<8 x double> [[R1]], <8 x double> %recip, <8 x double> [[Q1]])
; CHECK: %nx.refined = call <8 x double> @llvm.copysign.v8f64(<8 x double> [[Q]], <8 x double> [[Q0]])
; CHECK: %ny.refined = call <8 x double> @llvm.copysign
; CHECK: %nz.refined = call <8 x double> @llvm.copysign
; CHECK: [[LEAST:%.*]] = call <8 x i64> @llvm.umin.v8i64(
; CHECK: [[GREATEST:%.*]] = call <8 x i64> @llvm.umax.v8i64(
; CHECK: icmp uge <8 x i64> [[LEAST]],
; CHECK: icmp ule <8 x i64> [[GREATEST]],
; CHECK: [[ALL:%.*]] = call i1 @llvm.vector.reduce.and.v8i1(
; CHECK: %divisors.safe = freeze i1 [[ALL]]
; CHECK: br i1 %divisors.safe, label %entry.divided, label %entry.exact, !prof
; CHECK: entry.exact:
; CHECK-NEXT: %nx.exact = fdiv <8 x double> %x, %len
; CHECK-NEXT: %ny.exact = fdiv <8 x double> %y, %len
; CHECK-NEXT: %nz.exact = fdiv <8 x double> %z, %len
; CHECK-NEXT: br label %entry.divided
; CHECK: entry.divided:
; CHECK-NEXT: %nx = phi <8 x double> [ %nx.refined, %entry ], [ %nx.exact, %entry.exact ]
; CHECK-NEXT: %ny = phi <8 x double> [ %ny.refined, %entry ], [ %ny.exact, %entry.exact ]
; CHECK-NEXT: %nz = phi <8 x double> [ %nz.refined, %entry ], [ %nz.exact, %entry.exact ]
; CHECK-NEXT: %late = fadd <8 x double> %nx, %ny
; CHECK-NEXT: %w = fdiv <8 x double> %late, %len
define <8 x double> @normalize(<8 x double> %x, <8 x double> %y, <8 x double> %z, <8 x double> %len) #0 {
entry:
  %nx = fdiv <8 x double> %x, %len
  %ny = fdiv <8 x double> %y, %len
  %nz = fdiv <8 x double> %z, %len
  %late = fadd <8 x double> %nx, %ny
  %w = fdiv <8 x double> %late, %len
  %s = fadd <8 x double> %w, %nz
  ret <8 x double> %s
}

; CHECK-LABEL: define <8 x double> @lone(
; CHECK-NEXT: entry:
; CHECK-NEXT: %q = fdiv <8 x double> %x, %d
; CHECK-NEXT: %r = fdiv <8 x double> %y, %e
; CHECK-NEXT: %s = fadd
define <8 x double> @lone(<8 x double> %x, <8 x double> %y, <8 x double> %d, <8 x double> %e) #0 {
entry:
  %q = fdiv <8 x double> %x, %d
  %r = fdiv <8 x double> %y, %e
  %s = fadd <8 x double> %q, %r
  ret <8 x double> %s
}

; CHECK-LABEL: define <8 x double> @no_fma(
; CHECK-NEXT: entry:
; CHECK-NEXT: %nx = fdiv <8 x double> %x, %len
; CHECK-NEXT: %ny = fdiv <8 x double> %y, %len
define <8 x double> @no_fma(<8 x double> %x, <8 x double> %y, <8 x double> %len) #1 {
entry:
  %nx = fdiv <8 x double> %x, %len
  %ny = fdiv <8 x double> %y, %len
  %s = fadd <8 x double> %nx, %ny
  ret <8 x double> %s
}

attributes #0 = { "target-features"="+avx,+avx2,+fma" }
attributes #1 = { "target-features"="+avx,+avx2" }
