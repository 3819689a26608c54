//! The surface-to-surface penalty contact with Coulomb friction ([`crate::equations::surface_contact`]):
//! total-Lagrangian (its surface points are carried by the particles' displacements); in 2D on the bodies'
//! polylines ([`SurfaceChain`]), in 3D on their triangulated surfaces ([`SurfaceMesh`]).

use super::{BuildContact, ContactBody, ContactContext, ContactInput, ContactModel};
use crate::equations::surface_contact::{
    SurfaceChain, SurfaceContact, SurfaceContactSettings, SurfaceContactState, SurfaceMesh,
};
use crate::error::SphError;
use crate::math::{Real, Vector};
use crate::particles::Particles;

impl BuildContact for SurfaceContactSettings {
    fn build<const D: usize>(
        &self,
        ctx: &ContactContext<'_, D>,
    ) -> Result<Box<dyn ContactModel<D>>, SphError> {
        if !self.is_valid() {
            let s = self;
            return Err(SphError::InvalidSetup(format!(
                "surface contact: stiffness scale {}, damping {}, friction {}, modulus {} Pa and density {} \
                 kg/m^3 must be finite and non-negative",
                s.stiffness_scale, s.damping, s.friction, s.modulus, s.density
            )));
        }
        let Some(reference) = &ctx.reference else {
            return Err(SphError::InvalidSetup(
                "the surface contact carries its surface points on the particles' displacements from the \
                 reference configuration: it needs the total-Lagrangian formulation"
                    .into(),
            ));
        };
        let settings = self.with_bodies(ctx.bodies.iter().map(|b| (b.modulus, b.density)));
        let surfaces = if D == 2 {
            if let Some(b) = ctx.meshes.iter().position(|m| !m.is_empty()) {
                return Err(SphError::InvalidSetup(format!(
                    "body `{}`: triangulated contact surfaces (`contact_mesh`) are for 3D models; a 2D body's \
                     contact surface is its `contact_surface` chains",
                    ctx.bodies[b].name
                )));
            }
            let chains = mapped_chains(ctx.surfaces, ctx.body_sizes, ctx.particles, ctx.bodies)?;
            SurfaceContact::new(
                &chains,
                reference.positions,
                reference.spacing,
                reference.carriers,
            )
        } else {
            let meshes = mapped_meshes(ctx.meshes, ctx.body_sizes, ctx.particles, ctx.bodies)?;
            SurfaceContact::from_meshes(
                &meshes,
                reference.positions,
                reference.spacing,
                reference.carriers,
            )
        };
        Ok(Box::new(SurfaceContactModel { settings, surfaces }))
    }
}

/// Surface-to-surface contact: the surfaces of every body and the settings.
#[derive(Clone, Debug)]
pub struct SurfaceContactModel<const D: usize> {
    /// The settings, modulus and density filled in.
    pub settings: SurfaceContactSettings,
    /// The surfaces and their state.
    pub surfaces: SurfaceContact<D>,
}

impl<const D: usize> ContactModel<D> for SurfaceContactModel<D> {
    fn stable_time_step(&self, mass: &[Real], cfl: Real) -> Real {
        self.surfaces.stable_time_step(&self.settings, mass, cfl)
    }
    fn accelerations(&mut self, input: &ContactInput<'_, D>, dt: Real, out: &mut [Vector<D>]) {
        let f = &input.fields;
        self.surfaces
            .update_geometry(f.position, input.reference, f.velocity, input.deformation);
        out.fill(Vector::<D>::zeros());
        self.surfaces
            .add_accelerations(&self.settings, f.mass, dt, out);
    }
    fn trial_accelerations(&self, input: &ContactInput<'_, D>, out: &mut [Vector<D>]) {
        // On a copy of the surfaces: the trial must not change the contact's state (its friction slips).
        let mut trial = self.clone();
        trial.accelerations(input, 0.0, out);
    }
    fn energy(&self, _input: &ContactInput<'_, D>) -> Real {
        self.surfaces.energy(&self.settings)
    }
    fn max_pressure(&self, _mass: &[Real], _contact: &[Vector<D>]) -> Real {
        self.surfaces.max_pressure()
    }
    fn in_contact(&self, contact: &[Vector<D>]) -> Vec<bool> {
        // The particles beside the contact, not every carrier of their surface points.
        self.surfaces.particles_in_contact(contact.len())
    }
    fn surface_penetration(&self) -> Option<(Real, usize)> {
        let (depth, particle) = self.surfaces.deepest_penetration();
        Some((depth, particle as usize))
    }
    fn passed_through(&self) -> Option<(Real, usize)> {
        self.surfaces
            .passed_through()
            .map(|(depth, particle)| (depth, particle as usize))
    }
    fn surfaces(&self) -> Option<&SurfaceContact<D>> {
        Some(&self.surfaces)
    }
    fn saved_state(&self) -> Vec<u8> {
        postcard::to_stdvec(&self.surfaces.saved_state())
            .expect("the surface-contact state encodes")
    }
    fn restore_state(&mut self, bytes: &[u8], input: &ContactInput<'_, D>) -> Result<(), String> {
        let state: SurfaceContactState<D> = postcard::from_bytes(bytes)
            .map_err(|e| format!("the surface-contact state does not decode ({e})"))?;
        let f = &input.fields;
        let mut surfaces = self.surfaces.clone();
        if !surfaces.restore_state(
            state,
            f.position,
            input.reference,
            f.velocity,
            input.deformation,
        ) {
            return Err(format!(
                "the surface-contact state does not fit the model's {} surface vertices",
                surfaces.len()
            ));
        }
        self.surfaces = surfaces;
        Ok(())
    }
}

/// The bodies' contact-surface chains with their particle indices mapped to the solver's order, checked.
fn mapped_chains<const D: usize>(
    chains: &[Vec<SurfaceChain<D>>],
    body_sizes: &[usize],
    particles: &Particles<D>,
    bodies: &[ContactBody<'_>],
) -> Result<Vec<Vec<SurfaceChain<D>>>, SphError> {
    let mut new_index = vec![0u32; particles.len()];
    for (i, &o) in particles.original_index.iter().enumerate() {
        new_index[o as usize] = i as u32;
    }
    let mut first = 0;
    let mut mapped = Vec::with_capacity(chains.len());
    for (b, body_chains) in chains.iter().enumerate() {
        if body_chains.is_empty() {
            return Err(SphError::InvalidSetup(format!(
                "body `{}` has no contact surface; the surface contact needs one on every body",
                bodies[b].name
            )));
        }
        let mut out = Vec::with_capacity(body_chains.len());
        for chain in body_chains {
            let n = chain.particles.len();
            if chain.offsets.len() != n || chain.normals.len() != n || n < 2 {
                return Err(SphError::InvalidSetup(format!(
                    "body `{}`: a contact surface needs at least 2 vertices, each with an offset and a normal \
                     ({n} vertices, {} offsets, {} normals)",
                    bodies[b].name,
                    chain.offsets.len(),
                    chain.normals.len()
                )));
            }
            if let Some(k) = chain
                .normals
                .iter()
                .position(|n| !(n.norm() > 0.0 && n.iter().all(|x| x.is_finite())))
            {
                return Err(SphError::InvalidSetup(format!(
                    "body `{}`: contact-surface vertex {k} has no outward normal (a part one particle thin?)",
                    bodies[b].name
                )));
            }
            if let Some(&k) = chain.particles.iter().find(|&&k| k >= body_sizes[b]) {
                return Err(SphError::InvalidSetup(format!(
                    "body `{}`: contact-surface vertex on particle {k} of {}",
                    bodies[b].name, body_sizes[b]
                )));
            }
            let mut c = chain.clone();
            for k in c.particles.iter_mut() {
                *k = new_index[first + *k] as usize;
            }
            out.push(c);
        }
        mapped.push(out);
        first += body_sizes[b];
    }
    Ok(mapped)
}

/// The particles of one body's surface vertices, their offsets and normals, checked.
fn check_vertices<const D: usize>(
    body: &ContactBody<'_>,
    size: usize,
    particles: &[usize],
    offsets: &[Vector<D>],
    normals: &[Vector<D>],
) -> Result<(), SphError> {
    let n = particles.len();
    if offsets.len() != n || normals.len() != n {
        return Err(SphError::InvalidSetup(format!(
            "body `{}`: each contact-surface vertex needs an offset and a normal ({n} vertices, {} offsets, {} \
             normals)",
            body.name,
            offsets.len(),
            normals.len()
        )));
    }
    if let Some(k) = normals
        .iter()
        .position(|n| !(n.norm() > 0.0 && n.iter().all(|x| x.is_finite())))
    {
        return Err(SphError::InvalidSetup(format!(
            "body `{}`: contact-surface vertex {k} has no outward normal (a part one particle thin?)",
            body.name
        )));
    }
    if let Some(&k) = particles.iter().find(|&&k| k >= size) {
        return Err(SphError::InvalidSetup(format!(
            "body `{}`: contact-surface vertex on particle {k} of {size}",
            body.name
        )));
    }
    Ok(())
}

/// The bodies' triangulated contact surfaces (3D) with their particle indices mapped to the solver's order,
/// checked: every body needs one, each triangle three distinct vertices of its mesh.
fn mapped_meshes<const D: usize>(
    meshes: &[Vec<SurfaceMesh<D>>],
    body_sizes: &[usize],
    particles: &Particles<D>,
    bodies: &[ContactBody<'_>],
) -> Result<Vec<Vec<SurfaceMesh<D>>>, SphError> {
    let mut new_index = vec![0u32; particles.len()];
    for (i, &o) in particles.original_index.iter().enumerate() {
        new_index[o as usize] = i as u32;
    }
    let mut first = 0;
    let mut mapped = Vec::with_capacity(bodies.len());
    for (b, body) in bodies.iter().enumerate() {
        let body_meshes = meshes.get(b).map_or(&[][..], |m| &m[..]);
        if body_meshes.iter().all(|m| m.triangles.is_empty()) {
            return Err(SphError::InvalidSetup(format!(
                "body `{}` has no triangulated contact surface (`contact_mesh`); the surface contact in 3D needs \
                 one on every body",
                body.name
            )));
        }
        let mut out = Vec::with_capacity(body_meshes.len());
        for mesh in body_meshes {
            check_vertices(
                body,
                body_sizes[b],
                &mesh.particles,
                &mesh.offsets,
                &mesh.normals,
            )?;
            let n = mesh.particles.len();
            if let Some(t) = mesh
                .triangles
                .iter()
                .find(|t| t.iter().any(|&v| v >= n) || t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
            {
                return Err(SphError::InvalidSetup(format!(
                    "body `{}`: contact-surface triangle {t:?} does not name three distinct vertices of {n}",
                    body.name
                )));
            }
            let mut m = mesh.clone();
            for k in m.particles.iter_mut() {
                *k = new_index[first + *k] as usize;
            }
            out.push(m);
        }
        mapped.push(out);
        first += body_sizes[b];
    }
    Ok(mapped)
}
