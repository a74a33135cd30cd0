; RUN: %opt -passes=shaderjit-split -S %s | FileCheck %s

; shaderjit-split is a module pass: for every function with a
; "shaderjit.dependent" argument it adds an internal loader and reader, the
; shade signature followed by (ptr %planes, i64 %pixel), returning the shade
; type. A function without one is left alone, and the originals are kept.

; CHECK: define double @test(
; CHECK: define double @plain(
; CHECK: define internal double @test.loader(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u, ptr %planes, i64 %pixel) {
; CHECK: define internal double @test.reader(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u, ptr %planes, i64 %pixel) {
; CHECK-NOT: @plain.

define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %B = fmul double %x, %x
  %A = fmul double %B, %p
  ret double %A
}

define double @plain(double %p, double "shaderjit.pixel" %x) {
entry:
  %A = fmul double %x, %p
  ret double %A
}
