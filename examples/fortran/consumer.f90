! Minimal Fortran consumer of the aerorom C API (iso_c_binding): load a model table, step one
! blade section through a sinusoidal pitch motion (alpha = 4 + 2 sin(omega t) deg, k = 0.1) and
! print the loads. Usage: consumer_f MODEL.h5
! Build: gfortran consumer.f90 <build>/lib/libaerorom.a -lstdc++ -lfmt \
!        -L/usr/lib/x86_64-linux-gnu/hdf5/serial -lhdf5 -lpthread -o consumer_f
module aerorom
  use, intrinsic :: iso_c_binding
  implicit none
  integer(c_int), parameter :: AEROROM_OK = 0, AEROROM_E_INPUT = 2

  type, bind(c) :: aerorom_inputs
    real(c_double) :: U, alpha, alphadot, hdot, delta, deltadot
  end type
  type, bind(c) :: aerorom_loads
    real(c_double) :: cl, cm, cd, chm
    integer(c_int) :: out_of_grid
  end type

  interface
    function aerorom_model_open(path, model) bind(c, name="aerorom_model_open") result(st)
      import :: c_char, c_ptr, c_int
      character(kind=c_char), intent(in) :: path(*)
      type(c_ptr), intent(out) :: model
      integer(c_int) :: st
    end function
    subroutine aerorom_model_close(model) bind(c, name="aerorom_model_close")
      import :: c_ptr
      type(c_ptr), value :: model
    end subroutine
    function aerorom_model_info(model, n_poles, n_loads, n_motions, chord, a) bind(c, name="aerorom_model_info") result(st)
      import :: c_ptr, c_int, c_double
      type(c_ptr), value :: model
      integer(c_int), intent(out) :: n_poles, n_loads, n_motions
      real(c_double), intent(out) :: chord, a
      integer(c_int) :: st
    end function
    function aerorom_section_create(model, options, section) bind(c, name="aerorom_section_create") result(st)
      import :: c_ptr, c_int
      type(c_ptr), value :: model, options
      type(c_ptr), intent(out) :: section
      integer(c_int) :: st
    end function
    subroutine aerorom_section_destroy(section) bind(c, name="aerorom_section_destroy")
      import :: c_ptr
      type(c_ptr), value :: section
    end subroutine
    function aerorom_section_reset(section, inputs) bind(c, name="aerorom_section_reset") result(st)
      import :: c_ptr, c_int, aerorom_inputs
      type(c_ptr), value :: section
      type(aerorom_inputs), intent(in) :: inputs
      integer(c_int) :: st
    end function
    function aerorom_section_step(section, dt, inputs, loads) bind(c, name="aerorom_section_step") result(st)
      import :: c_ptr, c_int, c_double, aerorom_inputs, aerorom_loads
      type(c_ptr), value :: section
      real(c_double), value :: dt
      type(aerorom_inputs), intent(in) :: inputs
      type(aerorom_loads), intent(out) :: loads
      integer(c_int) :: st
    end function
    function aerorom_last_error() bind(c, name="aerorom_last_error") result(msg)
      import :: c_ptr
      type(c_ptr) :: msg
    end function
  end interface

contains

  function last_error() result(s)
    character(len=:), allocatable :: s
    character(kind=c_char), pointer :: chars(:)
    integer :: n
    interface
      function strlen(p) bind(c, name="strlen") result(n)
        import :: c_ptr, c_size_t
        type(c_ptr), value :: p
        integer(c_size_t) :: n
      end function
    end interface
    type(c_ptr) :: p
    p = aerorom_last_error()
    n = int(strlen(p))
    call c_f_pointer(p, chars, [n])
    allocate(character(len=n) :: s)
    s = transfer(chars(1:n), s)
  end function

end module

program consumer
  use aerorom
  implicit none
  type(c_ptr) :: model, section
  type(aerorom_inputs) :: inp
  type(aerorom_loads) :: ld
  integer(c_int) :: st, np, nl, nm
  real(c_double) :: chord, a, U, b, omega, dt, t
  real(c_double), parameter :: pi = 3.14159265358979323846d0, d2r = pi / 180d0, mach = 0.4d0, k = 0.1d0
  character(len=512) :: path
  integer :: j

  call get_command_argument(1, path)
  st = aerorom_model_open(trim(path) // c_null_char, model)
  if (st /= AEROROM_OK) then
    print '(a,i0,2a)', 'aerorom_model_open failed, status ', st, ': ', last_error()
    stop 1
  end if
  st = aerorom_model_info(model, np, nl, nm, chord, a)
  print '(a,i0,a,i0,a,i0,a)', 'model: ', np, ' poles, ', nl, ' loads, ', nm, ' motions'
  st = aerorom_section_create(model, c_null_ptr, section)
  if (st /= AEROROM_OK) then
    print '(2a)', 'aerorom_section_create failed: ', last_error()
    stop 1
  end if
  call aerorom_model_close(model)

  U = mach * a
  b = 0.5d0 * chord
  omega = k * U / b
  dt = 2d0 * pi / omega / 200d0
  inp = aerorom_inputs(U, 4d0 * d2r, 2d0 * d2r * omega, 0d0, 0d0, 0d0)
  st = aerorom_section_reset(section, inp)
  print '(a)', 't_s,alpha_deg,cl,cm,cd,out_of_grid'
  do j = 1, 600
    t = j * dt
    inp%alpha = (4d0 + 2d0 * sin(omega * t)) * d2r
    inp%alphadot = 2d0 * d2r * omega * cos(omega * t)
    st = aerorom_section_step(section, dt, inp, ld)
    if (st /= AEROROM_OK) then
      print '(2a)', 'aerorom_section_step failed: ', last_error()
      stop 1
    end if
    if (mod(j, 20) == 0) print '(f10.6,",",f8.4,3(",",f10.6),",",i0)', t, inp%alpha / d2r, ld%cl, ld%cm, ld%cd, ld%out_of_grid
  end do
  inp%U = -1d0
  st = aerorom_section_step(section, dt, inp, ld)
  print '(a,i0,3a)', 'negative speed -> status ', st, ' (', last_error(), ')'
  call aerorom_section_destroy(section)
  if (st /= AEROROM_E_INPUT) stop 1
end program
