; RUN: %opt -passes=shaderjit-split -S %s 2>%t.err | FileCheck %s
; RUN: FileCheck --check-prefix=ERR %s < %t.err

; Two returns, one per arm of a pixel branch: splitShader refuses, says why,
; and leaves the module as it found it (no half-built loader or reader).

; ERR: shaderjit-split: test: the shade function has several returns
; CHECK: define double @test(
; CHECK-NOT: @test.loader
; CHECK-NOT: @test.reader

define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %x, 0.0
  br i1 %c, label %a, label %b
a:
  %A = fmul double %x, %p
  ret double %A
b:
  ret double %p
}
