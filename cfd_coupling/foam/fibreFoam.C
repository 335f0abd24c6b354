/*  fibreFoam: unresolved CFD–DEM of fibre networks (docs/coupling.md).

    Volume-averaged incompressible Navier–Stokes, PISO, "model B" (Zhou et al. 2010, set I):
      ∂(εu)/∂t + ∇·(φu) − ∇·(εν∇u) = −∇p + (B + G − K_sl u)/ρ_f                      (F1)
      ∂ε/∂t + ∇·φ = 0,   φ = ε_f u_f·S_f                                                 (F2)
    p kinematic and without the hydrostatic part (the DEM adds buoyancy), ε the void fraction,
    K_sl the drag coefficient and B = K_sl u* + S with S the beads' drag reaction averaged over the
    fluid step and u* the velocity the DEM saw (C3)-(C5): implicit in u for stability, equal to S
    when u does not change over the step; G an optional driving pressure gradient (periodic
    domains).

    The DEM (libfibredem) runs in-process: the case's DEM file (constant/couplingProperties
    `demCase`) runs its stage chain, and the stages that ask for a coupled fluid sub-step each
    fluid step. Every rank runs the same DEM on the whole grid; the exchanged fields are gathered
    and scattered over the (uniform Cartesian) mesh. This file is the only one that includes
    OpenFOAM; the DEM side is fibredem/interactions/fluid_solver.hpp.
*/
#include "fvCFD.H"
#include "pisoControl.H"
#include "cyclicPolyPatch.H"
#include "fibredem/interactions/fluid_solver.hpp"

#include <cstdio>
#include <stdexcept>

namespace
{

// The uniform Cartesian grid the mesh is, and the index on it of each local cell.
struct GridMap
{
    fibredem::FluidGrid grid;
    labelList index;
    scalar minEdge = 0;
};

GridMap gridMap(const fvMesh& mesh)
{
    GridMap m;
    const boundBox box(mesh.points(), true);
    vector lo(vector::uniform(GREAT)), hi(vector::uniform(-GREAT));
    forAll(mesh.cells(), c)
    {
        const boundBox cb(mesh.cells()[c].points(mesh.faces(), mesh.points()), false);
        lo = min(lo, cb.span());
        hi = max(hi, cb.span());
    }
    reduce(lo, minOp<vector>());
    reduce(hi, maxOp<vector>());
    const label total = returnReduce(mesh.nCells(), sumOp<label>());
    const char* axis = "xyz";
    for (direction a = 0; a < 3; ++a)
    {
        if (hi[a] - lo[a] > 1e-6*hi[a])
        {
            FatalErrorInFunction
                << "fibreFoam needs a uniform Cartesian mesh (one blockMesh block, "
                << "simpleGrading (1 1 1)): cell edges in " << axis[a] << " range from "
                << lo[a] << " to " << hi[a] << " m" << exit(FatalError);
        }
        m.grid.lo[a] = box.min()[a];
        m.grid.hi[a] = box.max()[a];
        m.grid.cells[a] = label(std::lround(box.span()[a]/lo[a]));
    }
    m.minEdge = cmptMin(lo);
    if (label(m.grid.size()) != total)
    {
        FatalErrorInFunction
            << "fibreFoam needs a uniform Cartesian mesh filling its bounding box: "
            << m.grid.cells[0] << " x " << m.grid.cells[1] << " x " << m.grid.cells[2]
            << " cells of the box, but the mesh has " << total << exit(FatalError);
    }
    for (const polyPatch& p : mesh.boundaryMesh())
    {
        if (isA<cyclicPolyPatch>(p) && p.size())
        {
            const vector n = cmptMag(p.faceAreas()[0]);
            m.grid.periodic[n.x() >= n.y() && n.x() >= n.z() ? 0 : n.y() >= n.z() ? 1 : 2] = true;
        }
    }
    for (direction a = 0; a < 3; ++a)
    {
        bool periodic = m.grid.periodic[a];
        reduce(periodic, orOp<bool>());
        m.grid.periodic[a] = periodic;
    }
    m.index.setSize(mesh.nCells());
    const vectorField& C = mesh.C();
    forAll(C, c)
    {
        label ijk[3];
        for (direction a = 0; a < 3; ++a)
        {
            ijk[a] = label(std::floor((C[c][a] - m.grid.lo[a])/lo[a]));
        }
        m.index[c] = ijk[0] + m.grid.cells[0]*(ijk[1] + m.grid.cells[1]*ijk[2]);
    }
    return m;
}

// couplingProperties `exchange`: which fields cross; the fluid velocity always does.
fibredem::Exchange readExchange(const dictionary& dict)
{
    const wordList names(dict.get<wordList>("exchange"));
    const wordList known{"velocity", "momentum", "voidfraction"};
    fibredem::Exchange ex{false, false};
    bool velocity = false;
    for (const word& n : names)
    {
        if (n == "velocity") velocity = true;
        else if (n == "momentum") ex.momentum = true;
        else if (n == "voidfraction") ex.voidfraction = true;
        else
        {
            FatalIOErrorInFunction(dict)
                << "exchange: unknown field '" << n << "'; fibreFoam exchanges " << known
                << exit(FatalIOError);
        }
    }
    if (!velocity)
    {
        FatalIOErrorInFunction(dict)
            << "exchange: 'velocity' (fluid to DEM) is required; got " << names
            << exit(FatalIOError);
    }
    return ex;
}

class FoamFluid final : public fibredem::FluidSolver
{
public:
    FoamFluid
    (
        Time& runTime, fvMesh& mesh, pisoControl& piso, const dictionary& coupling,
        volVectorField& U, volScalarField& p, surfaceScalarField& phi
    )
    :
        runTime_(runTime), mesh_(mesh), piso_(piso), U_(U), p_(p), phi_(phi),
        map_(gridMap(mesh)),
        exchange_(readExchange(coupling)),
        rho_("rho", dimDensity, coupling.get<scalar>("rho")),
        nu_("nu", dimViscosity, coupling.get<scalar>("nu")),
        maxCo_(coupling.getOrDefault<scalar>("maxCo", 1)),
        gradP_
        (
            "drivingPressureGradient", dimPressure/dimLength,
            coupling.getOrDefault<vector>("drivingPressureGradient", Zero)
        ),
        eps_
        (
            IOobject("voidfraction", runTime.timeName(), mesh, IOobject::NO_READ,
                     IOobject::AUTO_WRITE),
            mesh, dimensionedScalar("one", dimless, 1.0), zeroGradientFvPatchScalarField::typeName
        ),
        Ksl_
        (
            IOobject("Ksl", runTime.timeName(), mesh),
            mesh, dimensionedScalar("zero", dimDensity/dimTime, 0.0), zeroGradientFvPatchScalarField::typeName
        ),
        B_
        (
            IOobject("dragSource", runTime.timeName(), mesh, IOobject::NO_READ,
                     IOobject::AUTO_WRITE),
            mesh, dimensionedVector("zero", dimForce/dimVolume, Zero),
            zeroGradientFvPatchVectorField::typeName
        )
    {
        if (rho_.value() <= 0 || nu_.value() <= 0)
        {
            FatalIOErrorInFunction(coupling)
                << "rho and nu must be positive, got rho " << rho_.value() << " kg/m^3, nu "
                << nu_.value() << " m^2/s" << exit(FatalIOError);
        }
        eps_.oldTime();  // keep ε of the previous step for ∂ε/∂t
        runTime.functionObjects().start();
        setRefCell(p, piso.dict(), pRefCell_, pRefValue_);
        mesh.setFluxRequired(p.name());
        const scalar co = courant(max(mag(U)).value());
        Info<< "fibreFoam: " << map_.grid.cells[0] << " x " << map_.grid.cells[1] << " x "
            << map_.grid.cells[2] << " cells of " << map_.minEdge << " m; fluid step "
            << runTime.deltaTValue() << " s; Courant number at start " << co << nl << endl;
        if (co > maxCo_)
        {
            FatalErrorInFunction
                << "the Courant number at start, |U| dt / dx = " << co << ", exceeds maxCo "
                << maxCo_ << " (couplingProperties): use deltaT <= "
                << runTime.deltaTValue()*maxCo_/co << " s in system/controlDict"
                << exit(FatalError);
        }
    }

    fibredem::FluidGrid grid() const override { return map_.grid; }
    fibredem::Exchange exchange() const override { return exchange_; }
    double density() const override { return rho_.value(); }
    double viscosity() const override { return rho_.value()*nu_.value(); }
    double time_step() const override { return runTime_.deltaTValue(); }

    std::vector<double> velocity() const override
    {
        List<vector> ug(label(map_.grid.size()), Zero);
        forAll(U_, c)
        {
            ug[map_.index[c]] = U_[c];
        }
        Pstream::listCombineGather(ug, plusEqOp<vector>());
        Pstream::listCombineScatter(ug);
        std::vector<double> u(3*ug.size());
        forAll(ug, g)
        {
            for (direction a = 0; a < 3; ++a) u[3*g + a] = ug[g][a];
        }
        return u;
    }

    void advance(const fibredem::ExchangeFields& f) override
    {
        ++runTime_;
        forAll(eps_, c)
        {
            const label g = map_.index[c];
            eps_[c] = f.void_fraction[g];
            Ksl_[c] = f.drag_coefficient[g];
            for (direction a = 0; a < 3; ++a)
            {
                B_[c][a] = Ksl_[c]*f.velocity_used[3*g + a] + f.drag_source[3*g + a];  // (C5)
            }
        }
        eps_.correctBoundaryConditions();
        solveFlow();
        const scalar co = courant(0);
        if (co > 5*maxCo_)
        {
            FatalErrorInFunction
                << "the flow became unstable at t = " << runTime_.timeName()
                << " s: Courant number " << co << " (maxCo " << maxCo_
                << "); reduce deltaT in system/controlDict" << exit(FatalError);
        }
        runTime_.write();
        runTime_.functionObjects().execute();
    }

    void message(const std::string& text) const override
    {
        Info<< text.c_str() << endl;
    }

private:
    // Largest face Courant number of φ/ε_f, or |u| dt / dx_min when that is larger.
    scalar courant(scalar speed) const
    {
        const scalarField sumPhi
        (
            fvc::surfaceSum(mag(phi_/fvc::interpolate(eps_)))().primitiveField()
        );
        const scalar co = 0.5*gMax(sumPhi/mesh_.V().field())*runTime_.deltaTValue();
        return max(co, speed*runTime_.deltaTValue()/map_.minEdge);
    }

    // (F1)-(F2), PISO as in pisoFoam with ε in the time, convection, viscous and pressure terms.
    void solveFlow()
    {
        volVectorField& U = U_;
        volScalarField& p = p_;
        const surfaceScalarField epsf(fvc::interpolate(eps_));
        fvVectorMatrix UEqn
        (
            fvm::ddt(eps_, U) + fvm::div(phi_, U)
          - fvm::Sp(fvc::ddt(eps_) + fvc::div(phi_), U)
          - fvm::laplacian(nu_*epsf, U)
          - fvc::div(nu_*eps_*dev2(T(fvc::grad(U))))
         ==
            (B_ + gradP_)/rho_ - fvm::Sp(Ksl_/rho_, U)
        );
        UEqn.relax();
        if (piso_.momentumPredictor())
        {
            solve(UEqn == -fvc::grad(p));
        }
        while (piso_.correct())
        {
            const volScalarField rAU(1.0/UEqn.A());
            volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p));
            surfaceScalarField phiHbyA("phiHbyA", epsf*fvc::flux(HbyA));
            adjustPhi(phiHbyA, U, p);
            const surfaceScalarField Dp("Dp", epsf*fvc::interpolate(rAU));
            while (piso_.correctNonOrthogonal())
            {
                fvScalarMatrix pEqn
                (
                    fvm::laplacian(Dp, p) == fvc::div(phiHbyA) + fvc::ddt(eps_)
                );
                pEqn.setReference(pRefCell_, pRefValue_);
                pEqn.solve(mesh_.solver(p.select(piso_.finalInnerIter())));
                if (piso_.finalNonOrthogonalIter())
                {
                    phi_ = phiHbyA - pEqn.flux();
                }
            }
            U = HbyA - rAU*fvc::grad(p);
            U.correctBoundaryConditions();
        }
    }

    Time& runTime_;
    fvMesh& mesh_;
    pisoControl& piso_;
    volVectorField& U_;
    volScalarField& p_;
    surfaceScalarField& phi_;
    const GridMap map_;
    const fibredem::Exchange exchange_;
    const dimensionedScalar rho_;
    const dimensionedScalar nu_;
    const scalar maxCo_;
    const dimensionedVector gradP_;  // G [Pa/m]: −∇p of a mean flow through a periodic domain
    volScalarField eps_, Ksl_;
    volVectorField B_;
    label pRefCell_ = 0;
    scalar pRefValue_ = 0;
};

} // namespace


int main(int argc, char *argv[])
{
    argList::addNote
    (
        "Unresolved CFD-DEM of fibre networks: the DEM chain of constant/couplingProperties"
        " `demCase`, its coupled stages sub-stepped in this flow (docs/coupling.md)."
    );
    #include "setRootCase.H"
    #include "createTime.H"
    #include "createMesh.H"
    pisoControl piso(mesh);

    volScalarField p
    (
        IOobject("p", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
        mesh
    );
    volVectorField U
    (
        IOobject("U", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
        mesh
    );
    surfaceScalarField phi
    (
        IOobject("phi", runTime.timeName(), mesh, IOobject::READ_IF_PRESENT,
                 IOobject::AUTO_WRITE),
        fvc::flux(U)
    );
    const IOdictionary coupling
    (
        IOobject("couplingProperties", runTime.constant(), mesh, IOobject::MUST_READ,
                 IOobject::NO_WRITE)
    );
    const fileName caseDir = runTime.globalPath();
    const fileName demCase = caseDir/coupling.get<fileName>("demCase");
    const fileName demOutput = coupling.getOrDefault<fileName>("demOutput", "dem");
    const word from = coupling.getOrDefault<word>("from", word::null);

    FoamFluid fluid(runTime, mesh, piso, coupling, U, p, phi);

    // Every rank runs the same DEM; the master writes its results, the others their own copy.
    const fileName outDir =
        Pstream::master() ? caseDir/demOutput : runTime.path()/demOutput;
    std::FILE* progress = Pstream::master() ? stderr : std::fopen("/dev/null", "w");
    try
    {
        fibredem::run_coupled_case(demCase, outDir, from, fluid, progress);
    }
    catch (const std::exception& e)
    {
        FatalErrorInFunction << e.what() << exit(FatalError);
    }
    if (progress != stderr) std::fclose(progress);
    runTime.writeNow();
    runTime.functionObjects().end();
    Info<< "fibreFoam: DEM results in " << outDir << nl << "End" << nl << endl;
    return 0;
}
