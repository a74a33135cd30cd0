; RUN: %opt -passes=shaderjit-split -S %s | FileCheck %s

; A side effect is reader-live (CachingAnalysis.cpp step 1) although it
; feeds no returned value: the reader keeps the store and the branch that
; controls it; the loader, a whole run of the shader, has it once too. (The
; dialect has no side effects after canonicalization; this is the safety
; net.)

; CHECK-LABEL: define internal double @test.loader(
; CHECK: then:
; CHECK-NEXT: store double %x, ptr @out
; CHECK-NOT: store
; CHECK-LABEL: define internal double @test.reader(
; CHECK: br i1 %c, label %then, label %join
; CHECK: then:
; CHECK-NEXT: store double %x, ptr @out
; CHECK-NOT: store

@out = global double 0.0
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %p, 0.0
  br i1 %c, label %then, label %join
then:
  store double %x, ptr @out
  br label %join
join:
  ret double %x
}
