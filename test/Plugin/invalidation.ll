; RUN: %opt -passes='require<shaderjit-deps>,require<shaderjit-caching>' \
; RUN:   -debug-pass-manager -disable-output %s 2>&1 \
; RUN:   | FileCheck --check-prefix=ONCE %s
; RUN: %opt -passes='require<shaderjit-caching>,invalidate<shaderjit-varying>,require<shaderjit-caching>' \
; RUN:   -debug-pass-manager -disable-output %s 2>&1 \
; RUN:   | FileCheck --check-prefix=VARYING %s
; RUN: %opt -passes='require<shaderjit-caching>,invalidate<loops>,require<shaderjit-caching>' \
; RUN:   -debug-pass-manager -disable-output %s 2>&1 \
; RUN:   | FileCheck --check-prefix=LOOPS %s
; RUN: %opt -passes='require<shaderjit-caching>,invalidate<shaderjit-regions>,require<shaderjit-caching>' \
; RUN:   -debug-pass-manager -disable-output %s 2>&1 \
; RUN:   | FileCheck --check-prefix=REGIONS %s
; RUN: %opt -passes='function(require<shaderjit-caching>),shaderjit-split,function(require<shaderjit-caching>)' \
; RUN:   -debug-pass-manager -disable-output %s 2>&1 \
; RUN:   | FileCheck --check-prefix=SPLIT %s

; How the analyses share and invalidate their results.

; Both dependence analyses use one ControlRegions.
; ONCE: Running analysis: shaderjit::DependenceAnalysis on test
; ONCE: Running analysis: shaderjit::ControlRegionsAnalysis on test
; ONCE: Running analysis: shaderjit::VaryingAnalysis on test
; ONCE-NOT: Running analysis: shaderjit::ControlRegionsAnalysis

; Each dependence result is invalidated under its own analysis's key, and
; the caching result with it.
; VARYING: Running pass: InvalidateAnalysisPass<shaderjit::VaryingAnalysis
; VARYING-NOT: Invalidating analysis: shaderjit::DependenceAnalysis
; VARYING: Invalidating analysis: shaderjit::VaryingAnalysis on test
; VARYING-NOT: Invalidating analysis: shaderjit::DependenceAnalysis
; VARYING: Invalidating analysis: shaderjit::CachingAnalysis on test
; VARYING-NEXT: Running pass: RequireAnalysisPass<shaderjit::CachingAnalysis
; VARYING-NEXT: Running analysis: shaderjit::CachingAnalysis on test
; VARYING-NEXT: Running analysis: shaderjit::VaryingAnalysis on test
; VARYING-NEXT: Invalidating analysis

; The dependence results hold loops: they go with LoopAnalysis. The regions
; hold blocks only and stay.
; LOOPS: Running pass: InvalidateAnalysisPass<llvm::LoopAnalysis
; LOOPS-NEXT: Invalidating analysis: LoopAnalysis on test
; LOOPS-NEXT: Invalidating analysis: shaderjit::DependenceAnalysis on test
; LOOPS-NEXT: Invalidating analysis: shaderjit::VaryingAnalysis on test
; LOOPS-NEXT: Invalidating analysis: shaderjit::CachingAnalysis on test
; LOOPS-NEXT: Running pass: RequireAnalysisPass<shaderjit::CachingAnalysis

; They go with the regions they point into, too.
; REGIONS: Running pass: InvalidateAnalysisPass<shaderjit::ControlRegionsAnalysis
; REGIONS-NEXT: Invalidating analysis: shaderjit::ControlRegionsAnalysis on test
; REGIONS-NEXT: Invalidating analysis: shaderjit::DependenceAnalysis on test
; REGIONS-NEXT: Invalidating analysis: shaderjit::VaryingAnalysis on test
; REGIONS-NEXT: Invalidating analysis: shaderjit::CachingAnalysis on test

; The split adds functions and changes none: the shader's results stay.
; SPLIT: Running pass: shaderjit::SplitShaderPass on [module]
; SPLIT-NOT: Invalidating analysis: {{.*}} on test
; SPLIT-NOT: Running analysis: shaderjit::CachingAnalysis on test
; SPLIT: Running analysis: shaderjit::CachingAnalysis on test.loader
; SPLIT-NOT: Running analysis: shaderjit::CachingAnalysis on test{{$}}

define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %x, 0.0
  br i1 %c, label %then, label %join
then:
  %A = fmul double %x, %p
  br label %join
join:
  %B = phi double [ %A, %then ], [ %u, %entry ]
  ret double %B
}
