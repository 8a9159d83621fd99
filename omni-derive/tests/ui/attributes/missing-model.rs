use omni::NonholonomicModel;

#[derive(NonholonomicModel)]
struct Disk {
    m: f64,
}

fn main() {
    let _ = Disk::equations();
}
