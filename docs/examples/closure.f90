! Evaluating a fitted closure from Fortran (docs/using-closures.md): the C evaluator
! docs/examples/closure.c called through bind(C).  tests/test_closure_c.py builds this file
! and checks it against Closure.predict for every form.
!
! Build:  cc -O2 -std=c99 -c closure.c -o closure.o
!         gfortran -O2 closure.f90 closure.o -lm -o closure_f
! Run:    ./closure_f jc_gbeta.flat < points.txt
!         (the .flat file as written from Python; each input line "R m E gamma A v0" in SI units;
!         prints the closure's value [SI] and 1 inside / 0 outside its fitted range)
module cohesive_closure
  use iso_c_binding, only: c_double, c_int, c_long
  implicit none
  interface
    real(c_double) function cohesive_closure_eval(ia, fa, R, m, E, gamma, A, v0) bind(C)
      import :: c_long, c_double
      integer(c_long), intent(in) :: ia(*)
      real(c_double), intent(in) :: fa(*)
      real(c_double), value :: R, m, E, gamma, A, v0
    end function
    integer(c_int) function cohesive_closure_in_range(ia, fa, R, m, E, gamma, A, v0) bind(C)
      import :: c_long, c_double, c_int
      integer(c_long), intent(in) :: ia(*)
      real(c_double), intent(in) :: fa(*)
      real(c_double), value :: R, m, E, gamma, A, v0
    end function
  end interface
end module

program closure_f
  use cohesive_closure
  implicit none
  character(len=:), allocatable :: ints, floats
  character(len=4096) :: path
  integer(c_long), allocatable :: ia(:)
  real(c_double), allocatable :: fa(:)
  real(c_double) :: x(6)
  integer :: u, ios

  call get_command_argument(1, path)
  open (newunit=u, file=trim(path), status="old", action="read")
  call read_line(u, ints)
  call read_line(u, floats)
  close (u)
  allocate (ia(count_words(ints)), fa(count_words(floats)))
  read (ints, *) ia
  read (floats, *) fa
  do
    read (*, *, iostat=ios) x
    if (ios /= 0) exit
    write (*, "(es26.17e3, 1x, i1)") cohesive_closure_eval(ia, fa, x(1), x(2), x(3), x(4), x(5), x(6)), &
      cohesive_closure_in_range(ia, fa, x(1), x(2), x(3), x(4), x(5), x(6))
  end do

contains

  subroutine read_line(u, line)  ! one whole line, any length
    integer, intent(in) :: u
    character(len=:), allocatable, intent(out) :: line
    character(len=1024) :: buf
    integer :: stat, n
    line = ""
    do
      read (u, "(a)", advance="no", iostat=stat, size=n) buf
      line = line//buf(:n)
      if (stat /= 0) exit  ! end of the line (or of the file)
    end do
  end subroutine

  integer function count_words(s)  ! blank-separated values on a line
    character(len=*), intent(in) :: s
    integer :: i
    logical :: inside
    count_words = 0
    inside = .false.
    do i = 1, len(s)
      if (s(i:i) /= " " .and. .not. inside) count_words = count_words + 1
      inside = s(i:i) /= " "
    end do
  end function

end program
